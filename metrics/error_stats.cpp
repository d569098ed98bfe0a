#include "metrics/error_stats.h"

#include <cmath>
#include <limits>
#include <vector>

#include "core/error.h"
#include "metrics/pooling.h"

namespace fxt::metrics {

double psnrFromMse(double mse, double peak) {
  if (mse == 0.0) return std::numeric_limits<double>::infinity();
  return 10.0 * std::log10(peak * peak / mse);
}

ErrorStats errorStats(const ChannelSet& reference, const ChannelSet& candidate, const Mask& mask,
                      const ErrorStatsSettings& settings) {
  if (!(settings.peak > 0.0) || !std::isfinite(settings.peak)) {
    throw makeError("error stats: PSNR peak {} must be in (0, inf)", settings.peak);
  }
  requireSameShape(reference, candidate);
  requireFiniteInside(reference, mask, "reference");
  requireFiniteInside(candidate, mask, "candidate");
  const std::size_t pixels = mask.count();
  if (pixels == 0) throw makeError("error stats: mask '{}' selects no pixels", mask.name());

  std::vector<double> absErrors;
  absErrors.reserve(pixels * reference.channelCount());
  double sum = 0.0, sumAbs = 0.0, sumSq = 0.0, maxAbs = 0.0;
  for (std::size_t c = 0; c < reference.channelCount(); ++c) {
    const auto ref = reference.planes[c];
    const auto cand = candidate.planes[c];
    for (std::size_t i = 0; i < ref.size(); ++i) {
      if (!mask[i]) continue;
      const double e = static_cast<double>(cand[i]) - static_cast<double>(ref[i]);
      const double a = std::abs(e);
      sum += e;
      sumAbs += a;
      sumSq += e * e;
      maxAbs = std::max(maxAbs, a);
      absErrors.push_back(a);
    }
  }
  ErrorStats s;
  s.samples = absErrors.size();
  const auto n = static_cast<double>(s.samples);
  s.mse = sumSq / n;
  s.rmse = std::sqrt(s.mse);
  s.mae = sumAbs / n;
  s.bias = sum / n;
  s.maxAbs = maxAbs;
  s.p50 = percentile(absErrors, 50.0);
  s.p95 = percentile(absErrors, 95.0);
  s.p99 = percentile(absErrors, 99.0);
  s.psnr = psnrFromMse(s.mse, settings.peak);
  return s;
}

}  // namespace fxt::metrics
