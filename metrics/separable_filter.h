// Separable 2D filtering of float planes (row 0 on top): the spatial filters of FLIP and the
// local statistics of SSIM. Both passes accumulate in double and run over rows in parallel;
// every output pixel depends only on the input, so the result is the same on any thread count.
#pragma once

#include <span>
#include <vector>

namespace fxt::metrics {

// How pixels past the image border are read.
enum class Border {
  kClampToEdge,  // the edge pixel repeats outward (FLIP: a border is not an edge)
  kZero,         // zero outside: with a convolved mask as divisor this is normalized convolution
};

// out(x, y) = sum_i sum_j kx[i] ky[j] in(x + i - r, y + j - r), r = (taps - 1) / 2 per kernel.
// Kernels have an odd number of finite taps, centered. Throws fxt::InvariantError otherwise.
// The intermediate and the output have the input's precision: float for FLIP's colour planes,
// double where a difference of two filtered values must be exact (SSIM's E[x^2] - mu^2).
std::vector<float> convolveSeparable(std::span<const float> in, int width, int height,
                                     std::span<const double> kx, std::span<const double> ky,
                                     Border border);
std::vector<double> convolveSeparable(std::span<const double> in, int width, int height,
                                      std::span<const double> kx, std::span<const double> ky,
                                      Border border);

}  // namespace fxt::metrics
