#include "pipeline/stress_axes.h"

#include "core/error.h"
#include "pipeline/setting_grid.h"
#include "scenes/stress_scene.h"

namespace fxt {

std::vector<std::string> expandStressScenes(const nlohmann::json& entry, const std::string& where) {
  if (!entry.contains("stress") || !entry["stress"].is_string()) {
    throw makeError("{}.stress: expected the name of a stress family", where);
  }
  for (const auto& [key, value] : entry.items()) {
    if (value.is_array() && value.empty()) throw makeError("{}.{}: an empty list expands to no scene", where, key);
    if (value.is_object() || value.is_null()) throw makeError("{}.{}: expected a number or an array of numbers", where, key);
  }
  std::vector<std::string> names;
  for (const EffectSetting& combination : expandSettings(entry, where)) {
    StressPoint point;
    for (const auto& [key, value] : combination.knobs) {
      if (key == "stress") {
        point.family = value.get<std::string>();
        continue;
      }
      if (!value.is_number()) throw makeError("{}.{}: expected a number or an array of numbers", where, key);
      point.values[key] = value.get<double>();
    }
    try {
      (void)stressFamily(point.family);
      names.push_back(stressSceneName(point));
    } catch (const Error& e) {
      throw makeError("{}: {}", where, e.what());
    }
  }
  return names;
}

}  // namespace fxt
