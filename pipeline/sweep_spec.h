// What a sweep runs: scenes, the ground-truth budgets (an axis of its own, for convergence
// studies), and the grid or list of shader settings per effect (docs/sweeps.md). `fxtruth run`
// is the built-in spec defaultRunSpec().
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/math.h"
#include "groundtruth/ao_settings.h"
#include "groundtruth/mb_settings.h"
#include "pipeline/setting_grid.h"
#include "pipeline/stability_summary.h"

namespace fxt {

struct SweepSpec {
  std::string name = "sweep";
  std::vector<std::string> scenes;  // built-in names, manifests or glTF files
  std::optional<ivec2> resolution;  // overrides every scene's
  // The ground-truth budgets: one entry per combination of the truth fields given as arrays
  // (target_stderr, min_samples, max_samples, replicates, seed, sampler, weighting). Radii come
  // from the shader settings (or the scene's).
  std::vector<AoSettings> aoTruths{AoSettings{}};
  bool heightField = true;  // also the height-field reference (AO decomposition)
  std::vector<MbSettings> mbTruths{MbSettings{}};  // every entry has the same exposure
  std::vector<EffectSetting> ao;          // AO shader settings, expanded
  std::vector<EffectSetting> motionBlur;  // motion-blur shader settings, expanded
  int timingRepeats = 3;                  // timed shader runs per row after a warm-up, [1, 100]
  StabilityLimits stability;              // the breaking points' limits (docs/stability.md)
  nlohmann::json source;                  // the spec as written (run.json records it)
};

// Throws fxt::Error naming the file and field (unknown fields too).
SweepSpec loadSweepSpec(const std::filesystem::path& file);
SweepSpec parseSweepSpec(const std::string& text, const std::filesystem::path& file);

// The README's main job: every built-in scene, each effect it asks for, both seed tiers plus
// a small radius/taps sweep, at a resolution that finishes in minutes on 2 cores.
SweepSpec defaultRunSpec();

}  // namespace fxt
