// Runs a sweep's plan (sweep_plan.h): per scene, the G-buffer, the ground truth of each effect
// the scene asks for at each budget (from the cache when it is there), then each row job (from
// the row store when it is there). Writes the tables, Pareto fronts, run.json, images and a
// summary (sweep_outputs.h); a rerun after an interrupt redoes only what is missing.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/image.h"
#include "metrics/comparison.h"
#include "pipeline/result_table.h"
#include "pipeline/sweep_plan.h"
#include "pipeline/sweep_session.h"
#include "pipeline/sweep_spec.h"
#include "scenes/asset_path.h"

namespace fxt {

// What a run would do, with what the store already holds. Loads scenes; traces nothing.
// `plan` (may be null) receives the whole plan after --filter, before --shard: what a
// partition is made of (the steps are the shard's).
std::vector<PlanStep> planSweep(const SweepSpec& spec, const RunOptions& options, SweepPlan* plan = nullptr);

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
  Versions versions;  // of this run: what its rows' keys name
};

// Everything one finished row was made from, for whatever judges rows beyond their metrics
// (the gate re-scores its baseline's output against the same truth).
struct RowContext {
  const SweepPlan& plan;
  const RowJob& job;
  const ResultRow& row;
  const Image& candidate;  // the shader's output
  const Image& truth;      // AO: the radius's truth; motion blur: the integrated truth
  const Image& gbuffer;    // the sharp frame both effects read
  const metrics::ComparisonConfig& config;  // how `candidate` was compared with `truth`
};
using RowObserver = std::function<void(const RowContext&)>;

// Throws fxt::Error when the plan has no rows (a spec that runs nothing is a mistake, not a
// pass); a shard (options.shard) with no rows returns no rows and writes nothing. With
// options.assemble every row comes from the store and nothing is traced; a row missing there
// throws fxt::Error naming how many and the first. `observer` (may be empty) sees every row, computed or from the store; a stored row
// whose output image is missing from the store is computed again.
SweepOutcome runSweep(const SweepSpec& spec, const RunOptions& options, const RowObserver& observer = {});

// The readable table of a run: scene, effect, setting, radius, taps, RMSE, FLIP, bias, ms.
std::string formatSummaryTable(const ResultTable& rows);

}  // namespace fxt
