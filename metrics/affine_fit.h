// Affine fit: how much of a candidate's error is a global gain and offset. Least squares over
// the mask for a and b minimizing mean((a s + b - g)^2), s the candidate and g the reference,
// then the error left after it. An AO shader whose error is mostly explained is right up to
// its intensity knob; one whose error is not has the wrong shape.
#pragma once

#include <cstddef>

#include "metrics/channel_set.h"
#include "metrics/mask.h"

namespace fxt::metrics {

struct AffineFit {
  std::size_t samples = 0;  // pixels in the mask x channels (one a and b for all channels)
  double gain = 1.0;        // a
  double offset = 0.0;      // b
  double mseBefore = 0.0;   // mean((s - g)^2)
  double mseAfter = 0.0;    // mean((a s + b - g)^2)
  double rmseAfter = 0.0;
  // 1 - mseAfter / mseBefore in [0, 1]: the share of the MSE a global gain/offset removes.
  // 0 when mseBefore is 0 (nothing to explain).
  double explainedShare = 0.0;
  // The candidate is constant over the mask: any gain fits, a = 0 and b = mean(g) are reported.
  bool degenerate = false;
};

// Throws fxt::Error for mismatched shapes, an empty mask or non-finite values inside it.
AffineFit affineFit(const ChannelSet& reference, const ChannelSet& candidate, const Mask& mask);

}  // namespace fxt::metrics
