#include "metrics/affine_fit.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace fxt::metrics {

AffineFit affineFit(const ChannelSet& reference, const ChannelSet& candidate, const Mask& mask) {
  requireSameShape(reference, candidate);
  requireFiniteInside(reference, mask, "reference");
  requireFiniteInside(candidate, mask, "candidate");
  if (mask.count() == 0) throw makeError("affine fit: mask '{}' selects no pixels", mask.name());

  // Every pooled (pixel, channel) sample in mask order: a callback keeps the passes identical.
  auto forEach = [&](auto&& f) {
    for (std::size_t c = 0; c < reference.channelCount(); ++c) {
      for (std::size_t i = 0; i < reference.pixelCount(); ++i) {
        if (mask[i])
          f(static_cast<double>(candidate.planes[c][i]),
            static_cast<double>(reference.planes[c][i]));
      }
    }
  };
  // Two passes (means, then centered sums): no cancellation when the values sit far from 0.
  double sumS = 0.0, sumG = 0.0;
  std::size_t n = 0;
  forEach([&](double s, double g) { sumS += s, sumG += g, ++n; });
  const auto count = static_cast<double>(n);
  const double meanS = sumS / count, meanG = sumG / count;
  double sss = 0.0, ssg = 0.0, before = 0.0;
  forEach([&](double s, double g) {
    sss += (s - meanS) * (s - meanS);
    ssg += (s - meanS) * (g - meanG);
    before += (s - g) * (s - g);
  });

  AffineFit fit;
  fit.samples = n;
  fit.degenerate = sss == 0.0;
  fit.gain = fit.degenerate ? 0.0 : ssg / sss;
  fit.offset = meanG - fit.gain * meanS;
  double after = 0.0;
  forEach([&](double s, double g) {
    const double r = fit.gain * s + fit.offset - g;
    after += r * r;
  });
  fit.mseBefore = before / count;
  fit.mseAfter = after / count;
  fit.rmseAfter = std::sqrt(fit.mseAfter);
  // The fit can only lower the MSE (a = 1, b = 0 is a candidate); rounding may not know it.
  fit.explainedShare =
      fit.mseBefore > 0.0 ? std::clamp(1.0 - fit.mseAfter / fit.mseBefore, 0.0, 1.0) : 0.0;
  return fit;
}

}  // namespace fxt::metrics
