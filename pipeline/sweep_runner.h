// Runs a sweep as a plan: per scene, the G-buffer, the ground truth of each effect the scene
// asks for (from the cache when it is there), then each shader setting and its comparison
// (from the row store when it is there). Writes tidy tables, the Pareto fronts, images and a
// summary; a rerun after an interrupt redoes only what is missing.
#pragma once

#include <filesystem>
#include <string>

#include "pipeline/result_table.h"
#include "pipeline/sweep_spec.h"
#include "scenes/asset_path.h"

namespace fxt {

struct RunOptions {
  std::filesystem::path output = "out";        // tables, images, summary.md
  std::filesystem::path cache = "out/cache";   // ground truth and finished rows
  std::string device;                          // Vulkan device ("" = lavapipe)
  std::filesystem::path shaders;               // shader folder ("" = the built-in one)
  bool images = true;                          // shader outputs and error maps as EXR
  SceneLoadOptions scenes;                     // --allow-outside-assets
};

struct PlanStep {
  std::string scene;
  std::string job;     // "gbuffer", "truth ao", "truth ao-heightfield", "truth mb", "shade+compare ..."
  std::string status;  // "cached", "to run", "skipped: ..."
};

// What a run would do, with what the cache already holds. Loads scenes; traces nothing.
std::vector<PlanStep> planSweep(const SweepSpec& spec, const RunOptions& options);

struct SweepOutcome {
  ResultTable rows;
  ResultTable pareto;
  double groundTruthSeconds = 0.0;  // computing (not loading) ground truth, G-buffers included
  double shaderSeconds = 0.0;       // host wall time of shader runs (device times are in rows)
  double metricSeconds = 0.0;
  double totalSeconds = 0.0;
  int rowsComputed = 0;
  int rowsReused = 0;
  int truthComputed = 0;
  int truthReused = 0;
};

SweepOutcome runSweep(const SweepSpec& spec, const RunOptions& options);

// The readable table of a run: scene, effect, setting, radius, taps, RMSE, FLIP, bias, ms.
std::string formatSummaryTable(const ResultTable& rows);

}  // namespace fxt
