#include "metrics/noise_aware.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace fxt::metrics {

double NoiseAwareMse::clampedRmse() const { return std::sqrt(std::max(mse, 0.0)); }

double twoSidedNormalQuantile(double level) {
  if (!(level > 0.0 && level < 1.0)) {
    throw makeError("confidence level {} must be in (0, 1)", level);
  }
  // P(|Z| > z) = erfc(z / sqrt 2) falls monotonically in z: bisect to double precision.
  const double tail = 1.0 - level;
  double lo = 0.0, hi = 40.0;
  for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) {
    const double mid = 0.5 * (lo + hi);
    (std::erfc(mid / std::sqrt(2.0)) > tail ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

NoiseAwareMse noiseAwareMse(const ChannelSet& reference, const ChannelSet& candidate,
                            const ChannelSet& referenceStderr, const Mask& mask,
                            const NoiseAwareSettings& settings) {
  const double z = twoSidedNormalQuantile(settings.confidenceLevel);
  if (settings.stderrDegreesOfFreedom && !(*settings.stderrDegreesOfFreedom >= 1.0)) {
    throw makeError("noise-aware MSE: stderr degrees of freedom {} must be >= 1",
                    *settings.stderrDegreesOfFreedom);
  }
  requireSameShape(reference, candidate);
  requireSameShape(reference, referenceStderr, "reference", "reference stderr");
  requireFiniteInside(reference, mask, "reference");
  requireFiniteInside(candidate, mask, "candidate");
  requireFiniteInside(referenceStderr, mask, "reference stderr");
  if (mask.count() == 0)
    throw makeError("noise-aware MSE: mask '{}' selects no pixels", mask.name());

  // With nu degrees of freedom, E[s^4] = sigma^4 (1 + 2/nu): the s^4 term is rescaled so the
  // variance estimate stays unbiased. nu = inf (sigma exact) gives the factor 1.
  const double nu =
      settings.stderrDegreesOfFreedom.value_or(std::numeric_limits<double>::infinity());
  const double fourthFactor = std::isinf(nu) ? 1.0 : (nu - 1.0) / (nu + 2.0);

  double sumSq = 0.0, sumVar = 0.0, sumTermVar = 0.0;
  std::size_t n = 0;
  for (std::size_t c = 0; c < reference.channelCount(); ++c) {
    const auto g = reference.planes[c];
    const auto s = candidate.planes[c];
    const auto se = referenceStderr.planes[c];
    for (std::size_t i = 0; i < g.size(); ++i) {
      if (!mask[i]) continue;
      if (se[i] < 0.0f) {
        const auto w = static_cast<std::size_t>(reference.width);
        throw makeError("reference stderr channel '{}' is negative ({}) at pixel ({}, {})",
                        referenceStderr.names[c], se[i], i % w, i / w);
      }
      const double e = static_cast<double>(s[i]) - static_cast<double>(g[i]);
      const double var = static_cast<double>(se[i]) * static_cast<double>(se[i]);
      sumSq += e * e;
      sumVar += var;
      sumTermVar += 4.0 * e * e * var - 2.0 * var * var * fourthFactor;
      ++n;
    }
  }
  NoiseAwareMse out;
  out.samples = n;
  const auto count = static_cast<double>(n);
  out.rawMse = sumSq / count;
  out.meanReferenceVariance = sumVar / count;
  out.mse = out.rawMse - out.meanReferenceVariance;
  // The sum estimates a sum of variances without bias; a negative total can only come from
  // sampling error when every term is tiny, and means "no spread we can see".
  out.standardError = std::sqrt(std::max(sumTermVar, 0.0)) / count;
  out.lower = out.mse - z * out.standardError;
  out.upper = out.mse + z * out.standardError;
  out.resolved = out.lower > 0.0;
  return out;
}

}  // namespace fxt::metrics
