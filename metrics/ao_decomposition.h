// The AO error split by cause (DESIGN.md, "height-field AO"): truth vs height field is what
// the screen lacks (no screen-space method can know it), height field vs shader is the
// effect's own sampling and filtering error, truth vs shader the total. With t, h, s the three
//   MSE(t, s) = MSE(t, h) + MSE(h, s) + 2 mean((h - t)(s - h))
// exactly; the cross term is reported so the parts add up. A negative cross term means the
// shader's error partly cancels the screen's (e.g. a shader that over-darkens where the
// height field misses occluders).
#pragma once

#include "metrics/channel_set.h"
#include "metrics/error_stats.h"
#include "metrics/mask.h"

namespace fxt::metrics {

struct AoDecomposition {
  ErrorStats screenLimit;  // reference truth, candidate height field
  ErrorStats shaderError;  // reference height field, candidate shader
  ErrorStats total;        // reference truth, candidate shader
  double crossTerm = 0.0;  // mean((h - t)(s - h)) over the pooled samples
};

// All three must be finite inside `mask` (intersect the valid masks of truth and height field,
// which are NaN on sky). Throws fxt::Error for mismatched shapes, an empty mask or NaN inside.
AoDecomposition decomposeAoError(const ChannelSet& truth, const ChannelSet& heightField,
                                 const ChannelSet& shader, const Mask& mask,
                                 const ErrorStatsSettings& settings = {});

}  // namespace fxt::metrics
