#include "metrics/separable_filter.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>

#include "core/error.h"

namespace fxt::metrics {

namespace {

// The position a tap reads for position p of a line of length n: p itself inside, the nearest
// edge pixel (clamp) or -1 (zero) outside.
int source(int p, int n, Border border) {
  if (p >= 0 && p < n) return p;
  return border == Border::kClampToEdge ? std::clamp(p, 0, n - 1) : -1;
}

// Along x: the interior accumulates tap by tap over the whole row (independent adds that
// vectorize, rather than one long dependent sum per pixel); the few border pixels go one by
// one. Both add the taps in the same order, so the result does not depend on the path.
template <typename T>
void horizontalPass(std::span<const T> in, std::span<T> out, int width, int height,
                    std::span<const double> k, Border border) {
  const int r = static_cast<int>(k.size() / 2);
  const auto w = static_cast<std::size_t>(width);
  tbb::parallel_for(tbb::blocked_range<int>(0, height), [&](const tbb::blocked_range<int>& rows) {
    std::vector<double> acc(w);
    for (int y = rows.begin(); y != rows.end(); ++y) {
      const T* src = in.data() + static_cast<std::size_t>(y) * w;
      T* dst = out.data() + static_cast<std::size_t>(y) * w;
      // Interior [begin, end): every tap of x lands inside the row.
      const int begin = std::min(r, width);
      const int end = std::max(begin, width - r);
      std::fill(acc.begin(), acc.end(), 0.0);
      for (int i = 0; i <= 2 * r; ++i) {
        const double weight = k[static_cast<std::size_t>(i)];
        for (int x = begin; x < end; ++x) {
          acc[static_cast<std::size_t>(x)] += weight * static_cast<double>(src[x + i - r]);
        }
      }
      for (int x = 0; x < width; ++x) {
        if (x >= begin && x < end) {
          dst[x] = static_cast<T>(acc[static_cast<std::size_t>(x)]);
          continue;
        }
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

// Along y: each output row is a weighted sum of whole input rows, accumulated row by row so
// the inner loop runs over contiguous memory.
template <typename T>
void verticalPass(std::span<const T> in, std::span<T> out, int width, int height,
                  std::span<const double> k, Border border) {
  const int r = static_cast<int>(k.size() / 2);
  const auto w = static_cast<std::size_t>(width);
  tbb::parallel_for(tbb::blocked_range<int>(0, height), [&](const tbb::blocked_range<int>& rows) {
    std::vector<double> acc(w);
    for (int y = rows.begin(); y != rows.end(); ++y) {
      std::fill(acc.begin(), acc.end(), 0.0);
      for (int i = -r; i <= r; ++i) {
        const int sy = source(y + i, height, border);
        if (sy < 0) continue;
        const double weight = k[static_cast<std::size_t>(i + r)];
        const T* src = in.data() + static_cast<std::size_t>(sy) * w;
        for (std::size_t x = 0; x < w; ++x) acc[x] += weight * static_cast<double>(src[x]);
      }
      T* dst = out.data() + static_cast<std::size_t>(y) * w;
      for (std::size_t x = 0; x < w; ++x) dst[x] = static_cast<T>(acc[x]);
    }
  });
}

template <typename T>
std::vector<T> convolve(std::span<const T> in, int width, int height, std::span<const double> kx,
                        std::span<const double> ky, Border border) {
  FXT_CHECK(width > 0 && height > 0);
  FXT_CHECK_EQ(in.size(), static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  FXT_CHECK(kx.size() % 2 == 1 && ky.size() % 2 == 1);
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
