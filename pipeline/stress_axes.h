// A sweep spec's stress-scene entry, {"stress": "slab", "gap_m": [0.001, 0.01], ...}: a scene
// family whose parameters given as arrays are axes, expanded into one stress scene name per
// combination (scenes/stress_scene.h; docs/stability.md).
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace fxt {

// Throws fxt::Error naming `where` and the field for a missing or unknown family, an unknown
// parameter, a value that is not a number or out of its range.
[[nodiscard]] std::vector<std::string> expandStressScenes(const nlohmann::json& entry, const std::string& where);

}  // namespace fxt
