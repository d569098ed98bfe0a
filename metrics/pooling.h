// Pooling: from a per-pixel map or a list of per-sample values to one number, kept apart from
// the metrics that make the maps (FLIP's map and SSIM's map are pooled the same way).
#pragma once

#include <span>

#include "metrics/mask.h"

namespace fxt::metrics {

// Mean of `map` over the pixels of `mask`, accumulated in double. Throws fxt::Error when the
// sizes differ, the mask is empty or a value inside it is not finite.
double maskedMean(std::span<const float> map, const Mask& mask);

// The p-th percentile, p in [0, 100], exactly (selection, no histogram): linear interpolation
// between the closest ranks, h = (n - 1) p / 100, as numpy's default ("type 7" of Hyndman &
// Fan 1996). Reorders `values`; throws fxt::Error when empty or p is out of range.
double percentile(std::span<double> values, double p);

}  // namespace fxt::metrics
