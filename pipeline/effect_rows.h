// One row job run now, in two steps. Shading: the effect built, its output run (read back and
// checked), then the plan's timing repeats. Finishing: the output compared with its truth over
// the masks, the float-vs-double twin, the stored output and images, and the row's setting,
// metric, timing and truth columns. The runner finishes one row while it builds and runs the
// next one's output, never during timed runs (sweep_runner.cpp), and adds the identity
// columns, stored rows or fresh ones alike.
#pragma once

#include <functional>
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

// What is left of a row once it is shaded; it reads the truth, the inputs, the plan and the
// session it was shaded with, which must outlive it. It may run on another thread.
using RowFinish = std::function<ComputedRow(RowTimes&)>;

// Shades the row now: `beforeTiming()` runs after the output run and before the timed runs
// (the runner finishes the previous row there). Adds the shading's wall time, less that call,
// to `times`.
RowFinish shadeAoRow(SweepSession& session, const SweepPlan& plan, const RowJob& row, const AoRowTruth& truth,
                     const AoEffectInputs& inputs, RowTimes& times, const std::function<void()>& beforeTiming);

RowFinish shadeMotionBlurRow(SweepSession& session, const SweepPlan& plan, const RowJob& row, const MbTruth& truth,
                             const MbTruthJob& job, const MotionBlurInputs& inputs, RowTimes& times,
                             const std::function<void()>& beforeTiming);

// all, edges, moving, static (sky is left out by each comparison's valid mask).
std::vector<metrics::Mask> imageMasks(const Image& gbuffer);

// How a shader output is compared with its truth, for rows and for anything that re-scores an
// output against the same truth (the gate's baseline). `replicates` is the truth's; a sharp
// frame has no per-pixel error.
metrics::ComparisonConfig aoComparisonConfig(const Image& gbuffer, int replicates, bool errorMaps);
metrics::ComparisonConfig motionBlurComparisonConfig(const Image& sharp, bool sharpFrame, int replicates,
                                                     bool errorMaps);

}  // namespace fxt
