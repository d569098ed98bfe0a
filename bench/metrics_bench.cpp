// The metrics' separable filters (FLIP's colour and feature filters, SSIM's local sums) at
// the run's 320x180 and the benches' 640x360 (FLIP's radius at its default 67 pixels a degree is 9,
// SSIM's window 5).
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "metrics/separable_filter.h"

namespace fxt::metrics {
namespace {

// A normalized Gaussian of `radius` taps each side (sigma = radius / 3), as FLIP's and SSIM's.
std::vector<double> gaussian(int radius) {
  std::vector<double> k;
  double sum = 0.0;
  const double sigma = radius / 3.0;
  for (int i = -radius; i <= radius; ++i) sum += k.emplace_back(std::exp(-0.5 * i * i / (sigma * sigma)));
  for (double& v : k) v /= sum;
  return k;
}

template <typename T>
void SeparableFilter(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0)), h = w * 9 / 16, radius = static_cast<int>(state.range(1));
  std::vector<T> in(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  for (std::size_t i = 0; i < in.size(); ++i) in[i] = static_cast<T>(std::sin(0.01 * static_cast<double>(i)));
  const auto k = gaussian(radius);
  for (auto _ : state) {
    benchmark::DoNotOptimize(convolveSeparable(std::span<const T>(in), w, h, k, k, Border::kClampToEdge));
  }
  state.counters["pixels/s"] = benchmark::Counter(static_cast<double>(in.size()), benchmark::Counter::kIsIterationInvariantRate);
}

BENCHMARK_TEMPLATE(SeparableFilter, float)->Args({320, 9})->Args({640, 9});
BENCHMARK_TEMPLATE(SeparableFilter, double)->Args({320, 5})->Args({640, 5});

}  // namespace
}  // namespace fxt::metrics
