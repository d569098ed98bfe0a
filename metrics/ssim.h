// SSIM, the structural similarity index of Wang, Bovik, Sheikh & Simoncelli 2004, "Image
// Quality Assessment: From Error Visibility to Structural Similarity", IEEE TIP 13(4): local
// means mu, variances s^2 and covariance sigma_xy under an 11x11 Gaussian window (sigma 1.5 px):
//   SSIM = (2 mu_x mu_y + C1)(2 sigma_xy + C2) / ((mu_x^2 + mu_y^2 + C1)(s_x^2 + s_y^2 + C2))
// with C1 = (K1 L)^2, C2 = (K2 L)^2, K1 = 0.01, K2 = 0.03 and L the dynamic range.
//
// Borders and masks: a window sees only pixels inside the image and inside the support mask
// (the valid pixels), its weights renormalized over them (normalized convolution). So the map
// is defined at every support pixel, the border included (the paper's MATLAB code instead
// crops 5 px per side), and no sky pixel leaks into a window. No automatic downsampling.
// Multi-channel: one map per channel, averaged per pixel. Pooling is separate (pooling.h).
#pragma once

#include <vector>

#include "metrics/channel_set.h"
#include "metrics/mask.h"

namespace fxt::metrics {

struct SsimSettings {
  double dynamicRange = 1.0;  // L, the span of the values, (0, inf): 1 for AO visibility
};

struct SsimMap {
  int width = 0;
  int height = 0;
  std::vector<float> values;  // in [-1, 1] on the support, NaN outside it
};

// Throws fxt::Error for mismatched shapes, an empty support, a bad L, or a non-finite value of
// either image inside the support.
SsimMap ssimMap(const ChannelSet& reference, const ChannelSet& candidate, const Mask& support,
                const SsimSettings& settings = {});

}  // namespace fxt::metrics
