// Stress scenes: built-in procedural scene families whose parameters (distance from the origin,
// near/far ratio, slab thickness and gap, coplanar offset, grazing angle, velocity, exposure,
// image size) are sweep axes, each combination a scene named by its parameters
// ("stress-slab.distance_m=1000.gap_m=0.01"), so that a sweep can find where a tier or a
// production format breaks (docs/stability.md). Built as a manifest and loaded by the manifest
// loader, so every range check of scene_limits applies as well as each parameter's own.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "scenes/scene.h"

namespace fxt {

inline constexpr const char* kStressPrefix = "stress-";

struct StressParameter {
  std::string name;  // "gap_m": the unit is the suffix (m, deg, px, ratio) or none
  double min = 0.0;
  double max = 0.0;
  double fallback = 0.0;  // when a scene name leaves it out
  bool integer = false;
  std::string meaning;
  bool harderWhenSmaller = false;  // the direction a breaking-point curve walks (easy to hard)
};

struct StressFamily {
  std::string name;  // "slab"
  std::string description;
  std::vector<StressParameter> parameters;  // its own, then the ones every family shares
  bool ao = false;          // the effects a scene of it asks for: a static family no motion blur
  bool motionBlur = false;
};

// Every family, sorted by name.
[[nodiscard]] const std::vector<StressFamily>& stressFamilies();
// Throws fxt::Error listing the families for an unknown name.
[[nodiscard]] const StressFamily& stressFamily(const std::string& name);

// A family and its parameter values: what a stress scene name spells.
struct StressPoint {
  std::string family;
  std::map<std::string, double> values;  // only those given; the rest take their fallback

  [[nodiscard]] double value(const std::string& parameter) const;  // given or fallback
};

// True for a name loadScene hands to stressScene ("stress-...").
[[nodiscard]] bool isStressSceneName(const std::string& name);

// The canonical name: "stress-<family>" then ".<parameter>=<value>" in parameter-name order,
// shortest round-trip values. Validates like parseStressName.
[[nodiscard]] std::string stressSceneName(const StressPoint& point);

// The inverse. Throws fxt::Error naming the field for an unknown family or parameter, a value
// that is not a number, out of its range or not an integer where one is needed; `where` is
// prefixed to messages (a spec file and field, or the command line).
[[nodiscard]] StressPoint parseStressName(const std::string& name, const std::string& where = "");

// The scene: the family's geometry at its parameters, loaded through the manifest loader.
// `resolution` (a sweep's) stands for width_px / height_px where the name leaves them out.
[[nodiscard]] Scene stressScene(const std::string& name, std::optional<ivec2> resolution = std::nullopt);
// The manifest it is built from (tests and `fxtruth scenes`).
[[nodiscard]] std::string stressManifest(const StressPoint& point);

}  // namespace fxt
