// Runs a sweep's plan (sweep_plan.h): per scene, the G-buffer, the ground truth of each effect
// the scene asks for at each budget (from the cache when it is there), then each row job (from
// the row store when it is there). Writes the tables, Pareto fronts, run.json, images and a
// summary (sweep_outputs.h); a rerun after an interrupt redoes only what is missing.
#pragma once

#include <string>
#include <vector>

#include "pipeline/result_table.h"
#include "pipeline/sweep_plan.h"
#include "pipeline/sweep_session.h"
#include "pipeline/sweep_spec.h"

namespace fxt {

// What a run would do, with what the store already holds. Loads scenes; traces nothing.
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

// Throws fxt::Error when the plan has no rows (a spec that runs nothing is a mistake, not a pass).
SweepOutcome runSweep(const SweepSpec& spec, const RunOptions& options);

// The readable table of a run: scene, effect, setting, radius, taps, RMSE, FLIP, bias, ms.
std::string formatSummaryTable(const ResultTable& rows);

}  // namespace fxt
