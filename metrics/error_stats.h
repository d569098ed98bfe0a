// Pointwise error statistics of a candidate against its reference over a mask: MSE, RMSE, MAE,
// mean signed error (bias), max |error|, exact percentiles of |error| and PSNR.
// Error is candidate - reference: a positive AO bias means the shader leaves too much light.
// Channels are pooled as samples: every (pixel, channel) value counts once, so the RMSE is the
// root of the mean of the per-channel MSEs and a percentile ranks all channels' |error| at once.
#pragma once

#include <cstddef>

#include "metrics/channel_set.h"
#include "metrics/mask.h"

namespace fxt::metrics {

struct ErrorStatsSettings {
  double peak = 1.0;  // PSNR's peak signal value, in the channels' unit, (0, inf): 1 for AO
};

struct ErrorStats {
  std::size_t samples = 0;  // pixels in the mask x channels
  double mse = 0.0;         // mean of error^2
  double rmse = 0.0;        // sqrt(mse)
  double mae = 0.0;         // mean of |error|
  double bias = 0.0;        // mean of error (signed)
  double maxAbs = 0.0;      // largest |error|
  double p50 = 0.0;         // percentiles of |error| (pooling.h: linear between closest ranks)
  double p95 = 0.0;
  double p99 = 0.0;
  double psnr = 0.0;  // dB, 10 log10(peak^2 / mse); +inf when mse == 0 (nothing to measure)
};

// Throws fxt::Error for mismatched shapes, an empty mask, a bad peak, or a non-finite value
// of either image inside the mask (the comparison decides what to exclude before this).
ErrorStats errorStats(const ChannelSet& reference, const ChannelSet& candidate, const Mask& mask,
                      const ErrorStatsSettings& settings = {});

// PSNR in dB of a mean squared error against `peak`; +inf for mse == 0.
double psnrFromMse(double mse, double peak);

}  // namespace fxt::metrics
