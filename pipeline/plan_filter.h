// Which rows of a plan run: `--filter KEY=GLOB` on run, sweep and gate, with KEY one of scene,
// effect, setting (fnmatch globs). Several globs of one key: any may match; of different keys:
// all must.
#pragma once

#include <string>
#include <vector>

namespace fxt {

struct PlanFilter {
  std::vector<std::string> scenes;    // matched against the scene id and its name
  std::vector<std::string> effects;   // "ao", "motion_blur"
  std::vector<std::string> settings;  // the setting's label ("dx11 taps=16")

  [[nodiscard]] bool empty() const { return scenes.empty() && effects.empty() && settings.empty(); }
  [[nodiscard]] bool matches(const std::string& sceneId, const std::string& sceneName, const std::string& effect,
                             const std::string& setting) const;
  [[nodiscard]] std::string describe() const;  // "scene=cornell* effect=ao"
};

// Each item is "scene=GLOB", "effect=GLOB" or "setting=GLOB"; a bare GLOB is a scene. Throws
// fxt::Error naming the item.
PlanFilter parsePlanFilter(const std::vector<std::string>& items);

}  // namespace fxt
