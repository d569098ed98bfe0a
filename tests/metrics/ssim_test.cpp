// SSIM: known answers (identity, constant images), symmetry, a direct per-window evaluation of
// the documented definition, and the support mask keeping sky out of every window.
#include "metrics/ssim.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "core/error.h"
#include "metrics/pooling.h"
#include "synthetic.h"

namespace fxt::metrics::ssim_test {
namespace {

using fxt::testing::planeImage;
using fxt::testing::Rng;

constexpr double kC1 = 0.01 * 0.01, kC2 = 0.03 * 0.03;  // K1, K2 at L = 1

Image texture(std::uint64_t seed, int w, int h) {
  Rng rng(seed);
  return planeImage(w, h, "v", [&](int x, int y) {
    return 0.5 + 0.3 * std::sin(0.4 * x) * std::cos(0.3 * y) + 0.1 * rng.uniform();
  });
}

Image noisy(const Image& base, double sigma, std::uint64_t seed) {
  Image out = base;
  Rng rng(seed);
  for (float& v : out.channel("v")) v = static_cast<float>(v + sigma * rng.normal());
  return out;
}

SsimMap map(const Image& a, const Image& b, const Mask& support, double range = 1.0) {
  return ssimMap(channelSet(a, {"v"}), channelSet(b, {"v"}), support, {range});
}

// Holes in the support (sky), including one at the border.
Mask holey(int w, int h) {
  Mask m("valid", w, h, true);
  for (int y = 0; y < 6; ++y)
    for (int x = 10; x < 16; ++x) m.set(x, y, false);
  m.set(w - 1, h - 1, false);
  return m;
}

TEST(Ssim, IdenticalImagesAreExactlyOneEverywhereInTheSupport) {
  const Image a = texture(1, 40, 30);
  const Mask support = holey(40, 30);
  const SsimMap m = map(a, a, support);
  for (std::size_t i = 0; i < m.values.size(); ++i) {
    if (support[i]) {
      EXPECT_EQ(m.values[i], 1.0f) << i;
    } else {
      EXPECT_TRUE(std::isnan(m.values[i]));
    }
  }
  EXPECT_EQ(maskedMean(m.values, support), 1.0);
}

TEST(Ssim, ConstantImagesReduceToTheLuminanceTerm) {
  // No variance: SSIM = (2 c1 c2 + C1) / (c1^2 + c2^2 + C1), border pixels included.
  const double c1 = 0.6, c2 = 0.45;
  const Image a = planeImage(20, 12, "v", [&](int, int) { return c1; });
  const Image b = planeImage(20, 12, "v", [&](int, int) { return c2; });
  const double expected = (2.0 * c1 * c2 + kC1) / (c1 * c1 + c2 * c2 + kC1);
  for (float v : map(a, b, Mask("all", 20, 12, true)).values) EXPECT_NEAR(v, expected, 1e-6);
}

TEST(Ssim, IsSymmetricAndBelowOneForNoise) {
  const Image a = texture(2, 48, 32);
  const Image b = noisy(a, 0.05, 3);
  const Mask support = holey(48, 32);
  const SsimMap ab = map(a, b, support), ba = map(b, a, support);
  for (std::size_t i = 0; i < ab.values.size(); ++i) {
    if (support[i]) {
      EXPECT_EQ(ab.values[i], ba.values[i]);
    }
  }
  const double mean = maskedMean(ab.values, support);
  EXPECT_LT(mean, 0.95);
  EXPECT_GT(mean, 0.0);
  // More noise, less similarity.
  EXPECT_LT(maskedMean(map(a, noisy(a, 0.15, 3), support).values, support), mean);
}

TEST(Ssim, MatchesADirectWindowSumOfTheDefinition) {
  // The definition in ssim.h evaluated per pixel with an explicit 11 x 11 loop: Gaussian
  // weights (sigma 1.5) over the pixels inside both the image and the support, renormalized.
  const int w = 30, h = 24;
  const Image a = texture(4, w, h);
  const Image b = noisy(a, 0.08, 5);
  const Mask support = holey(w, h);
  const SsimMap fast = map(a, b, support);
  const auto pa = a.channel("v"), pb = b.channel("v");
  double worst = 0.0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (!support.at(x, y)) continue;
      double sw = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
      for (int dy = -5; dy <= 5; ++dy) {
        for (int dx = -5; dx <= 5; ++dx) {
          const int u = x + dx, v = y + dy;
          if (u < 0 || v < 0 || u >= w || v >= h || !support.at(u, v)) continue;
          const double wt = std::exp(-(dx * dx + dy * dy) / (2.0 * 1.5 * 1.5));
          const double p = pa[a.index(u, v)], q = pb[b.index(u, v)];
          sw += wt, sx += wt * p, sy += wt * q, sxx += wt * p * p, syy += wt * q * q,
              sxy += wt * p * q;
        }
      }
      const double mx = sx / sw, my = sy / sw;
      const double vx = sxx / sw - mx * mx, vy = syy / sw - my * my, cxy = sxy / sw - mx * my;
      const double s =
          (2 * mx * my + kC1) * (2 * cxy + kC2) / ((mx * mx + my * my + kC1) * (vx + vy + kC2));
      worst = std::max(worst, std::abs(s - fast.values[a.index(x, y)]));
    }
  }
  std::cout << "[ measured ] SSIM vs direct window sum: max difference " << worst << "\n";
  EXPECT_LT(worst, 1e-6);  // double sums; the map itself is stored as float
}

TEST(Ssim, PixelsOutsideTheSupportNeverReachAWindow) {
  const int w = 40, h = 30;
  const Image a = texture(6, w, h);
  const Image b = noisy(a, 0.05, 7);
  const Mask support = holey(w, h);
  Image a2 = a, b2 = b;
  for (std::size_t i = 0; i < support.pixelCount(); ++i) {
    if (!support[i]) a2.channel("v")[i] = std::nanf(""), b2.channel("v")[i] = 1e6f;
  }
  const SsimMap m1 = map(a, b, support), m2 = map(a2, b2, support);
  for (std::size_t i = 0; i < m1.values.size(); ++i) {
    if (support[i]) {
      EXPECT_EQ(m1.values[i], m2.values[i]);
    }
  }
}

TEST(Ssim, DynamicRangeScalesWithTheValues) {
  // SSIM(k x, k y; k L) = SSIM(x, y; L): 8-bit values with L = 255 read like [0, 1] with L = 1.
  const Image a = texture(8, 32, 24);
  const Image b = noisy(a, 0.05, 9);
  Image a255 = a, b255 = b;
  for (float& v : a255.channel("v")) v *= 255.0f;
  for (float& v : b255.channel("v")) v *= 255.0f;
  const Mask all("all", 32, 24, true);
  EXPECT_NEAR(maskedMean(map(a, b, all).values, all),
              maskedMean(map(a255, b255, all, 255.0).values, all), 1e-5);
}

TEST(Ssim, RejectsNonFiniteInsideTheSupportAndBadSettings) {
  Image a = texture(10, 16, 16);
  const Image b = a;
  a.channel("v")[5] = std::nanf("");
  EXPECT_THROW((void)map(a, b, Mask("all", 16, 16, true)), Error);
  EXPECT_THROW((void)map(b, b, Mask("all", 16, 16, true), 0.0), Error);
  EXPECT_THROW((void)map(b, b, Mask("none", 16, 16, false)), Error);
}

}  // namespace
}  // namespace fxt::metrics::ssim_test
