#include "metrics/pooling.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace fxt::metrics {

double maskedMean(std::span<const float> map, const Mask& mask) {
  if (map.size() != mask.pixelCount()) {
    throw makeError("pooling: map has {} pixels but mask '{}' has {}", map.size(), mask.name(),
                    mask.pixelCount());
  }
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < map.size(); ++i) {
    if (!mask[i]) continue;
    if (!std::isfinite(map[i])) {
      throw makeError("pooling: map value {} at pixel {} inside mask '{}' is not finite", map[i], i,
                      mask.name());
    }
    sum += map[i];
    ++n;
  }
  if (n == 0) throw makeError("pooling: mask '{}' selects no pixels", mask.name());
  return sum / static_cast<double>(n);
}

double percentile(std::span<double> values, double p) {
  if (values.empty()) throw makeError("percentile of no values");
  if (!(p >= 0.0 && p <= 100.0)) throw makeError("percentile {} is outside [0, 100]", p);
  const double h = static_cast<double>(values.size() - 1) * p / 100.0;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(lo), values.end());
  const double below = values[lo];
  if (lo + 1 >= values.size()) return below;
  // After nth_element everything past `lo` is >= values[lo]; the next rank is their minimum.
  const double above =
      *std::min_element(values.begin() + static_cast<std::ptrdiff_t>(lo + 1), values.end());
  return below + (h - static_cast<double>(lo)) * (above - below);
}

}  // namespace fxt::metrics
