// Separable filtering against a direct 2D sum, for both border rules and for images narrower
// than the kernel (every pixel a border pixel).
#include "metrics/separable_filter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "synthetic.h"

namespace fxt::metrics::separable_filter_test {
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

// Both passes written plainly: per pixel, the taps added in order into a double that starts at
// 0, the intermediate rounded to T. The filter's blocked, vectorized clones must give exactly
// these bits (the file is built without FMA contraction).
template <typename T>
std::vector<T> plainSeparable(const std::vector<T>& in, int w, int h, const std::vector<double>& kx,
                              const std::vector<double>& ky, Border border) {
  auto tap = [&](const std::vector<T>& plane, int x, int y, bool& inside) -> double {
    inside = x >= 0 && y >= 0 && x < w && y < h;
    if (!inside && border == Border::kZero) return 0.0;
    return static_cast<double>(plane[std::size_t(std::clamp(y, 0, h - 1) * w + std::clamp(x, 0, w - 1))]);
  };
  std::vector<T> tmp(in.size()), out(in.size());
  const int rx = int(kx.size() / 2), ry = int(ky.size() / 2);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      double sum = 0.0;
      bool inside = true;
      for (int i = -rx; i <= rx; ++i) {
        const double v = tap(in, x + i, y, inside);
        if (inside || border == Border::kClampToEdge) sum += kx[std::size_t(i + rx)] * v;
      }
      tmp[std::size_t(y * w + x)] = static_cast<T>(sum);
    }
  }
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      double sum = 0.0;
      bool inside = true;
      for (int j = -ry; j <= ry; ++j) {
        const double v = tap(tmp, x, y + j, inside);
        if (inside || border == Border::kClampToEdge) sum += ky[std::size_t(j + ry)] * v;
      }
      out[std::size_t(y * w + x)] = static_cast<T>(sum);
    }
  }
  return out;
}

template <typename T>
void expectSameBitsAsPlain(int w, int h, std::size_t taps) {
  fxt::testing::Rng rng(7);
  std::vector<double> kx(taps), ky(taps + 2);
  for (double& k : kx) k = rng.uniform() - 0.3;
  for (double& k : ky) k = rng.uniform() - 0.3;
  std::vector<T> in(std::size_t(w * h));
  for (T& v : in) v = static_cast<T>(rng.uniform() * 4.0 - 1.0);
  for (Border border : {Border::kClampToEdge, Border::kZero}) {
    SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h) + (border == Border::kZero ? " zero" : " clamp"));
    const auto fast = convolveSeparable(std::span<const T>(in), w, h, kx, ky, border);
    const auto plain = plainSeparable(in, w, h, kx, ky, border);
    ASSERT_EQ(fast.size(), plain.size());
    for (std::size_t i = 0; i < plain.size(); ++i) ASSERT_EQ(fast[i], plain[i]) << "pixel " << i;
  }
}

TEST(SeparableFilter, GivesTheBitsOfThePlainLoopsAcrossBlocksAndTails) {
  // Widths around the 16-pixel blocks: none whole, exactly one, several and a tail, and an
  // interior (width - taps + 1) that is a block plus one.
  for (auto [w, h] : {std::pair{15, 7}, std::pair{16, 5}, std::pair{53, 37}, std::pair{23, 3}, std::pair{320, 18}}) {
    expectSameBitsAsPlain<float>(w, h, 7);
    expectSameBitsAsPlain<double>(w, h, 7);
  }
  expectSameBitsAsPlain<float>(64, 40, 19);  // FLIP's radius 9
}

TEST(SeparableFilter, RefusesNonFiniteTaps) {
  // Past a zero border a tap multiplies zeros; an infinite one would make NaN of an edge.
  const std::vector<double> in(9, 1.0), one{1.0};
  for (double bad : {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()}) {
    const std::vector<double> k{bad, 1.0, 0.5};
    EXPECT_THROW(convolveSeparable(std::span<const double>(in), 3, 3, one, k, Border::kZero), InvariantError);
    EXPECT_THROW(convolveSeparable(std::span<const double>(in), 3, 3, k, one, Border::kClampToEdge), InvariantError);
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
}  // namespace fxt::metrics::separable_filter_test
