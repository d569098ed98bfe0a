// Separable filtering against a direct 2D sum, for both border rules and for images narrower
// than the kernel (every pixel a border pixel).
#include "metrics/separable_filter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "synthetic.h"

namespace fxt::metrics {
namespace {

std::vector<double> direct(const std::vector<double>& in, int w, int h,
                           const std::vector<double>& kx, const std::vector<double>& ky,
                           Border border) {
  const int rx = int(kx.size() / 2), ry = int(ky.size() / 2);
  std::vector<double> out(in.size());
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      double sum = 0.0;
      for (int j = -ry; j <= ry; ++j) {
        for (int i = -rx; i <= rx; ++i) {
          int sx = x + i, sy = y + j;
          if (sx < 0 || sy < 0 || sx >= w || sy >= h) {
            if (border == Border::kZero) continue;
            sx = std::clamp(sx, 0, w - 1), sy = std::clamp(sy, 0, h - 1);
          }
          sum += kx[std::size_t(i + rx)] * ky[std::size_t(j + ry)] * in[std::size_t(sy * w + sx)];
        }
      }
      out[std::size_t(y * w + x)] = sum;
    }
  }
  return out;
}

TEST(SeparableFilter, MatchesTheDirectSumForBothBordersAndTinyImages) {
  fxt::testing::Rng rng(1);
  std::vector<double> kx(7), ky(5);
  for (double& k : kx) k = rng.uniform() - 0.3;  // asymmetric, signed: catches flipped taps
  for (double& k : ky) k = rng.uniform() - 0.3;
  for (auto [w, h] : {std::pair{17, 11}, std::pair{3, 2}, std::pair{1, 9}}) {
    std::vector<double> in(std::size_t(w * h));
    for (double& v : in) v = rng.uniform();
    for (Border border : {Border::kClampToEdge, Border::kZero}) {
      SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h));
      const auto fast = convolveSeparable(std::span<const double>(in), w, h, kx, ky, border);
      const auto slow = direct(in, w, h, kx, ky, border);
      for (std::size_t i = 0; i < in.size(); ++i) EXPECT_NEAR(fast[i], slow[i], 1e-12);
    }
  }
}

TEST(SeparableFilter, ConvolutionOrientationFollowsTheFormula) {
  // out(x) = sum_i k[i] in(x + i - r): an impulse at x0 appears at x0 - (i - r), reversed.
  std::vector<float> in(9, 0.0f);
  in[4] = 1.0f;
  const std::vector<double> k{1.0, 2.0, 3.0}, one{1.0};
  const auto out = convolveSeparable(in, 9, 1, k, one, Border::kZero);
  EXPECT_EQ(out[3], 3.0f);  // reads in[3 + 2 - 1] with k[2]
  EXPECT_EQ(out[4], 2.0f);
  EXPECT_EQ(out[5], 1.0f);
}

}  // namespace
}  // namespace fxt::metrics
