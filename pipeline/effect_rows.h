// One row job run now: the shader at its setting (a warm-up, then the plan's timing repeats),
// compared with its truth over the masks; the row's setting, metric, timing and truth columns.
// The runner adds the identity columns (sweep_runner.cpp), stored rows or fresh ones alike.
#pragma once

#include <optional>

#include "core/image.h"
#include "effects/ao/ao_inputs.h"
#include "effects/motionblur/motion_blur_inputs.h"
#include "groundtruth/mb_truth.h"
#include "metrics/comparison.h"
#include "metrics/mask.h"
#include "pipeline/result_table.h"
#include "pipeline/sweep_plan.h"
#include "pipeline/sweep_session.h"

namespace fxt {

struct RowTimes {
  double shaderSeconds = 0.0;  // host wall time of the shader runs
  double metricSeconds = 0.0;
};

struct AoRowTruth {
  const Image& gbuffer;
  const Image& truth;              // the radius's ray-traced truth
  const Image* heightField;        // the radius's height-field reference, or null
  const AoTruthJob& job;
};

struct ComputedRow {
  ResultRow row;
  Image candidate;  // the shader's output (also kept in the session's output store)
};

ComputedRow computeAoRow(SweepSession& session, const SweepPlan& plan, const RowJob& row,
                         const AoRowTruth& truth, const AoEffectInputs& inputs, RowTimes& times);

ComputedRow computeMotionBlurRow(SweepSession& session, const SweepPlan& plan, const RowJob& row,
                                 const MbTruth& truth, const MbTruthJob& job,
                                 const MotionBlurInputs& inputs, RowTimes& times);

// all, edges, moving, static (sky is left out by each comparison's valid mask).
std::vector<metrics::Mask> imageMasks(const Image& gbuffer);

// How a shader output is compared with its truth, for rows and for anything that re-scores an
// output against the same truth (the gate's baseline). `replicates` is the truth's; a sharp
// frame has no per-pixel error.
metrics::ComparisonConfig aoComparisonConfig(const Image& gbuffer, int replicates, bool errorMaps);
metrics::ComparisonConfig motionBlurComparisonConfig(const Image& sharp, bool sharpFrame, int replicates,
                                                     bool errorMaps);

}  // namespace fxt
