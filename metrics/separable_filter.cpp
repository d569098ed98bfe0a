#include "metrics/separable_filter.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/instruction_set_clones.h"

namespace fxt::metrics {

namespace {

// The position a tap reads for position p of a line of length n: p itself inside, the nearest
// edge pixel (clamp) or -1 (zero) outside.
int source(int p, int n, Border border) {
  if (p >= 0 && p < n) return p;
  return border == Border::kClampToEdge ? std::clamp(p, 0, n - 1) : -1;
}

// The inner loop of both passes: out[j] = sum over taps t of k[t] * rows[t][j], j < n, the
// taps added in order from 0. Sixteen outputs at a time stay in registers while every tap is
// added (a sum over a whole row, re-read and re-written per tap, was load-bound). One clone
// per instruction set (FXT_INSTRUCTION_SET_CLONES); the file is built without FMA
// contraction (CMakeLists.txt), so every clone rounds each multiply and add as scalar code
// does: the same bits on any machine and in every path (but for which NaN a sum of +Inf and
// -Inf meeting a NaN pixel keeps, which the compiler's operand order decides).
template <typename T>
[[gnu::always_inline]] inline void weightedSumsOf(T* __restrict out, const T* const* rows, std::span<const double> k,
                                                  std::size_t n) {
  constexpr std::size_t kBlock = 16;
  std::size_t j = 0;
  for (; j + kBlock <= n; j += kBlock) {
    double sum[kBlock] = {};
    for (std::size_t t = 0; t < k.size(); ++t) {
      const T* src = rows[t] + j;
      for (std::size_t b = 0; b < kBlock; ++b) sum[b] += k[t] * static_cast<double>(src[b]);
    }
    for (std::size_t b = 0; b < kBlock; ++b) out[j + b] = static_cast<T>(sum[b]);
  }
  for (; j < n; ++j) {
    double sum = 0.0;
    for (std::size_t t = 0; t < k.size(); ++t) sum += k[t] * static_cast<double>(rows[t][j]);
    out[j] = static_cast<T>(sum);
  }
}
FXT_INSTRUCTION_SET_CLONES
void weightedSums(float* __restrict out, const float* const* rows, std::span<const double> k,
                  std::size_t n) {
  weightedSumsOf(out, rows, k, n);
}
FXT_INSTRUCTION_SET_CLONES
void weightedSums(double* __restrict out, const double* const* rows, std::span<const double> k,
                  std::size_t n) {
  weightedSumsOf(out, rows, k, n);
}

// Along x: the interior (every tap inside the row) goes through weightedSums, 16 pixels at a
// time; the few border pixels one by one. Both add the taps in the same order, so the result
// does not depend on the path.
template <typename T>
void horizontalPass(std::span<const T> in, std::span<T> out, int width, int height,
                    std::span<const double> k, Border border) {
  const int r = static_cast<int>(k.size() / 2);
  const auto w = static_cast<std::size_t>(width);
  tbb::parallel_for(tbb::blocked_range<int>(0, height), [&](const tbb::blocked_range<int>& rows) {
    std::vector<const T*> shifted(k.size());
    for (int y = rows.begin(); y != rows.end(); ++y) {
      const T* src = in.data() + static_cast<std::size_t>(y) * w;
      T* dst = out.data() + static_cast<std::size_t>(y) * w;
      // Interior [begin, end): every tap of x lands inside the row.
      const int begin = std::min(r, width);
      const int end = std::max(begin, width - r);
      // Tap t of pixel x reads x + t - r: the taps' rows are the source shifted by one each.
      if (begin < end) {  // then begin = r, and tap t's row starts at src + t
        for (std::size_t t = 0; t < k.size(); ++t) shifted[t] = src + t;
        weightedSums(dst + begin, shifted.data(), k, static_cast<std::size_t>(end - begin));
      }
      for (int x = 0; x < width; ++x) {
        if (x >= begin && x < end) continue;
        double sum = 0.0;
        for (int i = -r; i <= r; ++i) {
          const int sx = source(x + i, width, border);
          if (sx >= 0) sum += k[static_cast<std::size_t>(i + r)] * static_cast<double>(src[sx]);
        }
        dst[x] = static_cast<T>(sum);
      }
    }
  });
}

// Along y: each output row is a weighted sum of whole input rows (an edge row repeated, or a
// row of zeros, past the border), so the inner loop runs over contiguous memory.
template <typename T>
void verticalPass(std::span<const T> in, std::span<T> out, int width, int height,
                  std::span<const double> k, Border border) {
  const int r = static_cast<int>(k.size() / 2);
  const auto w = static_cast<std::size_t>(width);
  const std::vector<T> zeros(border == Border::kZero ? w : 0);
  tbb::parallel_for(tbb::blocked_range<int>(0, height), [&](const tbb::blocked_range<int>& rows) {
    std::vector<const T*> taps(k.size());
    for (int y = rows.begin(); y != rows.end(); ++y) {
      // (A zero tap adds +0 to a sum that starts at +0: the same bits as leaving it out.)
      for (int i = -r; i <= r; ++i) {
        const int sy = source(y + i, height, border);
        taps[static_cast<std::size_t>(i + r)] = sy < 0 ? zeros.data() : in.data() + static_cast<std::size_t>(sy) * w;
      }
      weightedSums(out.data() + static_cast<std::size_t>(y) * w, taps.data(), k, w);
    }
  });
}

template <typename T>
std::vector<T> convolve(std::span<const T> in, int width, int height, std::span<const double> kx,
                        std::span<const double> ky, Border border) {
  FXT_CHECK(width > 0 && height > 0);
  FXT_CHECK_EQ(in.size(), static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  FXT_CHECK(kx.size() % 2 == 1 && ky.size() % 2 == 1);
  // Finite taps: a tap past a zero border multiplies a row of zeros, which only an infinite
  // or NaN tap could turn into anything but +0.
  auto finite = [](double t) { return std::isfinite(t); };
  FXT_CHECK(std::all_of(kx.begin(), kx.end(), finite) && std::all_of(ky.begin(), ky.end(), finite));
  std::vector<T> tmp(in.size()), out(in.size());
  horizontalPass<T>(in, tmp, width, height, kx, border);
  verticalPass<T>(tmp, out, width, height, ky, border);
  return out;
}

}  // namespace

std::vector<float> convolveSeparable(std::span<const float> in, int width, int height,
                                     std::span<const double> kx, std::span<const double> ky,
                                     Border border) {
  return convolve(in, width, height, kx, ky, border);
}

std::vector<double> convolveSeparable(std::span<const double> in, int width, int height,
                                      std::span<const double> kx, std::span<const double> ky,
                                      Border border) {
  return convolve(in, width, height, kx, ky, border);
}

}  // namespace fxt::metrics
