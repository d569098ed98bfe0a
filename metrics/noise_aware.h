// Noise-aware MSE: the error of a candidate against the true image, when only a noisy ground
// truth g = t + n is known, with n unbiased and of known per-pixel variance sigma^2 (the GT's
// standard error squared, e.g. ao.stderr^2). Since E[(s - g)^2] = (s - t)^2 + sigma^2,
//   MSE_true ~ D = mean((s - g)^2 - sigma^2)
// is unbiased. Its confidence interval is a normal approximation conditional on the image
// (the GT noise is the only randomness), from the model variance of each term under Gaussian
// GT noise, with the uncertainty of an estimated sigma^2 (nu degrees of freedom) included:
//   Var(D) = (1/N^2) sum [4 delta^2 sigma^2 + 2 sigma^4 (1 + 1/nu)],  delta = s - t,
// estimated without bias by (1/N^2) sum [4 e^2 s^2 - 2 s^4 (nu - 1) / (nu + 2)], s^2 the
// estimated variance, e = s - g (docs/metrics.md derives it). Channels pool as samples.
#pragma once

#include <cstddef>
#include <optional>

#include "metrics/channel_set.h"
#include "metrics/mask.h"

namespace fxt::metrics {

struct NoiseAwareSettings {
  double confidenceLevel = 0.95;  // two-sided coverage of the interval, (0, 1)
  // Degrees of freedom of each pixel's variance estimate (replicates - 1 for a stderr from
  // independent replicates: 15 for the AO truth's 16), [1, inf). Unset: sigma is exact.
  std::optional<double> stderrDegreesOfFreedom;
};

struct NoiseAwareMse {
  std::size_t samples = 0;             // pixels in the mask x channels
  double rawMse = 0.0;                 // mean((s - g)^2): what a noise-blind metric reports
  double meanReferenceVariance = 0.0;  // mean(sigma^2): the part of rawMse the GT noise adds
  double mse = 0.0;                    // rawMse - meanReferenceVariance: unbiased, can be < 0
  double standardError = 0.0;          // sqrt of the estimated Var(mse)
  double lower = 0.0;                  // mse -+ z standardError (not clamped)
  double upper = 0.0;
  // False when the interval reaches down to 0 or below: the GT is too noisy to tell this
  // candidate's error from none. `mse` itself may then be negative; report clampedRmse().
  bool resolved = false;

  [[nodiscard]] double clampedRmse() const;  // sqrt(max(mse, 0))
};

// `referenceStderr` holds sigma per pixel and channel (a standard error, not a variance), in
// the same order as `reference`. Throws fxt::Error for mismatched shapes, an empty mask, bad
// settings, or a non-finite or negative stderr / non-finite value inside the mask.
NoiseAwareMse noiseAwareMse(const ChannelSet& reference, const ChannelSet& candidate,
                            const ChannelSet& referenceStderr, const Mask& mask,
                            const NoiseAwareSettings& settings = {});

// The standard normal quantile z with P(|Z| <= z) = level, level in (0, 1).
double twoSidedNormalQuantile(double level);

}  // namespace fxt::metrics
