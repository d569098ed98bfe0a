#include "metrics/ssim.h"

#include <array>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "metrics/separable_filter.h"

namespace fxt::metrics {

namespace {

// Wang et al. 2004, section III-C.
constexpr double kK1 = 0.01;
constexpr double kK2 = 0.03;
constexpr double kWindowSigma = 1.5;  // pixels
constexpr int kWindowRadius = 5;      // 11 x 11

std::vector<double> gaussianWindow() {
  std::vector<double> k;
  double sum = 0.0;
  for (int i = -kWindowRadius; i <= kWindowRadius; ++i) {
    k.push_back(std::exp(-0.5 * i * i / (kWindowSigma * kWindowSigma)));
    sum += k.back();
  }
  for (double& w : k) w /= sum;
  return k;
}

}  // namespace

SsimMap ssimMap(const ChannelSet& reference, const ChannelSet& candidate, const Mask& support,
                const SsimSettings& settings) {
  if (!(settings.dynamicRange > 0.0) || !std::isfinite(settings.dynamicRange)) {
    throw makeError("SSIM: dynamic range L = {} must be in (0, inf)", settings.dynamicRange);
  }
  requireSameShape(reference, candidate);
  requireFiniteInside(reference, support, "reference");
  requireFiniteInside(candidate, support, "candidate");
  if (support.count() == 0) throw makeError("SSIM: support mask '{}' is empty", support.name());

  const int w = reference.width, h = reference.height;
  const std::size_t n = reference.pixelCount();
  const auto window = gaussianWindow();
  const double c1 = (kK1 * settings.dynamicRange) * (kK1 * settings.dynamicRange);
  const double c2 = (kK2 * settings.dynamicRange) * (kK2 * settings.dynamicRange);
  // Local sums in double: the variances are differences E[x^2] - mu^2 of nearly equal
  // numbers, and float would leave errors of 1e-8, visible against C2 = 9e-4 L^2.
  std::vector<double> scratch(n);
  auto blur = [&](auto&& value) {
    for (std::size_t i = 0; i < n; ++i) scratch[i] = support[i] ? value(i) : 0.0;
    return convolveSeparable(std::span<const double>(scratch), w, h, window, window, Border::kZero);
  };
  // The window's mass on the support, > 0 at support pixels.
  const auto weight = blur([](std::size_t) { return 1.0; });

  SsimMap out{w, h, std::vector<float>(n, 0.0f)};
  for (std::size_t c = 0; c < reference.channelCount(); ++c) {
    // Outside the support the values may be NaN: they enter as zero weight, never as value.
    const auto pa = reference.planes[c], pb = candidate.planes[c];
    auto a = [&](std::size_t i) { return static_cast<double>(pa[i]); };
    auto b = [&](std::size_t i) { return static_cast<double>(pb[i]); };
    const auto sx = blur(a), sy = blur(b);
    const auto sxx = blur([&](std::size_t i) { return a(i) * a(i); });
    const auto syy = blur([&](std::size_t i) { return b(i) * b(i); });
    const auto sxy = blur([&](std::size_t i) { return a(i) * b(i); });
    for (std::size_t i = 0; i < n; ++i) {
      if (!support[i]) continue;
      const double wsum = weight[i];
      const double mx = sx[i] / wsum, my = sy[i] / wsum;
      const double vx = sxx[i] / wsum - mx * mx;
      const double vy = syy[i] / wsum - my * my;
      const double cxy = sxy[i] / wsum - mx * my;
      const double s =
          ((2.0 * mx * my + c1) * (2.0 * cxy + c2)) / ((mx * mx + my * my + c1) * (vx + vy + c2));
      out.values[i] += static_cast<float>(s);
    }
  }
  const auto channels = static_cast<float>(reference.channelCount());
  for (std::size_t i = 0; i < n; ++i) {
    out.values[i] = support[i] ? out.values[i] / channels : std::numeric_limits<float>::quiet_NaN();
  }
  return out;
}

}  // namespace fxt::metrics
