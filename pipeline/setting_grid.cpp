#include "pipeline/setting_grid.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <limits>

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

namespace {

// The most settings one effect's list may expand to: a million shader runs is days of work
// already, and a mistyped grid of 1e9 would exhaust memory before the first run.
constexpr std::uint64_t kMaxSettings = 1'000'000;

std::uint64_t saturatingProduct(std::uint64_t a, std::uint64_t b) {
  if (a == 0 || b == 0) return 0;
  return a > std::numeric_limits<std::uint64_t>::max() / b ? std::numeric_limits<std::uint64_t>::max() : a * b;
}

// The number of settings `list` expands to, counted from the axis sizes before anything is
// expanded, so an absurd grid is refused at once (exit 2) instead of exhausting memory.
std::uint64_t countSettings(const json& list, const std::string& where) {
  std::uint64_t total = 0;
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (!list[i].is_object()) continue;  // reported by the expansion
    std::uint64_t product = 1;
    std::string axes;
    for (const auto& [key, value] : list[i].items()) {
      const std::uint64_t n = value.is_array() ? value.size() : 1;
      if (n != 1) axes += fmt::format("{}{} {}", axes.empty() ? "" : " x ", n, key);
      product = saturatingProduct(product, n);
    }
    if (product > kMaxSettings) {
      throw makeError("{}[{}]: the grid of {} expands to {} settings, over the limit of {} per effect; "
                      "split the sweep into several specs",
                      where, i, axes, product, kMaxSettings);
    }
    total += product;
    if (total > kMaxSettings) {
      throw makeError("{}: the settings up to [{}] expand to {} settings, over the limit of {} per effect; "
                      "split the sweep into several specs",
                      where, i, total, kMaxSettings);
    }
  }
  return total;
}

}  // namespace

std::vector<EffectSetting> expandSettings(const json& settings, const std::string& where) {
  const json list = settings.is_array() ? settings : json::array({settings});
  std::vector<EffectSetting> out;
  out.reserve(countSettings(list, where));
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
