#include "pipeline/setting_grid.h"

#include "core/error.h"

namespace fxt {

using nlohmann::json;

const json* EffectSetting::knob(const std::string& name) const {
  for (const auto& [k, v] : knobs) {
    if (k == name) return &v;
  }
  return nullptr;
}

std::string EffectSetting::label() const {
  std::string out;
  if (const json* tier = knob("tier")) out = tier->is_string() ? tier->get<std::string>() : tier->dump();
  for (const auto& [k, v] : knobs) {
    if (k == "tier") continue;
    out += (out.empty() ? "" : " ") + k + "=" + (v.is_string() ? v.get<std::string>() : v.dump());
  }
  return out.empty() ? "default" : out;
}

std::vector<EffectSetting> expandSettings(const json& settings, const std::string& where) {
  const json list = settings.is_array() ? settings : json::array({settings});
  std::vector<EffectSetting> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string at = where + "[" + std::to_string(i) + "]";
    if (!list[i].is_object()) throw makeError("{}: expected an object of knobs", at);
    std::vector<EffectSetting> grid{EffectSetting{}};
    for (const auto& [key, value] : list[i].items()) {
      if (value.is_object() || value.is_null()) {
        throw makeError("{}.{}: expected a value or an array of values", at, key);
      }
      const json values = value.is_array() ? value : json::array({value});
      if (values.empty()) throw makeError("{}.{}: an empty list expands to no setting", at, key);
      std::vector<EffectSetting> next;
      for (const auto& partial : grid) {
        for (const auto& v : values) {
          if (v.is_array() || v.is_object()) throw makeError("{}.{}: nested lists are not knobs", at, key);
          EffectSetting s = partial;
          s.knobs.emplace_back(key, v);
          next.push_back(std::move(s));
        }
      }
      grid = std::move(next);
    }
    out.insert(out.end(), grid.begin(), grid.end());
  }
  return out;
}

}  // namespace fxt
