// The stability columns of a row (docs/results.md, "Stability"; docs/stability.md): the
// shader's float-vs-double deviation (its GPU output against the double twin of the same passes
// on the same stored inputs, so float arithmetic is told apart from the approximation), the
// output values outside the effect's range, and the truth's own health.
#pragma once

#include "core/image.h"
#include "effects/ao/ao_effect.h"
#include "effects/motionblur/motion_blur_effect.h"
#include "pipeline/result_table.h"

namespace fxt {

// fp.max, fp.rms, fp.pixels, fp.nonfinite and output.out_of_range for an AO run: V against the
// double twin's over the pixels either calls a surface (sky masked); out of range: V outside
// [0, 1].
void addAoStabilityColumns(ResultRow& row, const AoEffectInputs& inputs, const AoEffectSettings& settings,
                           const AoEffectRun& run);

// The same for motion blur over every pixel and channel; out of range: a channel outside the
// input colors' [min, max] (the reconstruction is a weighted mean of input colors) by more than
// float rounding.
void addMotionBlurStabilityColumns(ResultRow& row, const MotionBlurInputs& inputs, const MotionBlurRun& run);

// gt.nonfinite: pixels the truth has a value for (samples > 0) whose value or standard error in
// any of `channels` / `stderrChannels` is NaN or infinite.
void addTruthHealthColumns(ResultRow& row, const Image& truth, const std::vector<const char*>& channels,
                           const std::vector<const char*>& stderrChannels, const char* samplesChannel);

// The columns above that make a row fail the gate whatever the tolerances (docs/gate.md).
[[nodiscard]] std::int64_t outOfRangeCount(const ResultRow& row);

}  // namespace fxt
