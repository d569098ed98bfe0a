// Writing previews: the 8-bit sRGB codes by lookup (`srgb8`) against the powf formula they
// replaced, and a whole 320x180 RGB PNG (a run writes some 190 of them).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <vector>

#include "core/image.h"
#include "core/image_io.h"

namespace fxt {
namespace {

std::vector<float> rampValues() {
  std::vector<float> v(320 * 180 * 3);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<float>((i * 2654435761u) % 100000u) / 100000.0f;
  return v;
}

void SrgbCodes(benchmark::State& state) {
  const bool lookup = state.range(0) != 0;
  const std::vector<float> v = rampValues();
  std::vector<std::uint8_t> out(v.size());
  for (auto _ : state) {
    for (std::size_t i = 0; i < v.size(); ++i) {
      out[i] = lookup ? srgb8(v[i])
                      : static_cast<std::uint8_t>(std::lround(std::clamp(linearToSrgb(v[i]), 0.0f, 1.0f) * 255.0f));
    }
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["values/s"] = benchmark::Counter(static_cast<double>(v.size()), benchmark::Counter::kIsIterationInvariantRate);
}

void PngWrite(benchmark::State& state) {
  const std::vector<float> v = rampValues();
  Image image(320, 180);
  for (int c = 0; c < 3; ++c) {
    auto plane = image.addChannel(std::string(1, "RGB"[c]));
    std::copy_n(v.begin() + c * 320 * 180, 320 * 180, plane.begin());
  }
  const auto dir = std::filesystem::temp_directory_path() / "fxtruth-png-bench";
  std::filesystem::create_directories(dir);
  int i = 0;
  for (auto _ : state) writePng(image, {"R", "G", "B"}, dir / ("p" + std::to_string(i++ % 4) + ".png"));
  std::filesystem::remove_all(dir);
}

BENCHMARK(SrgbCodes)->Arg(0)->Arg(1);
BENCHMARK(PngWrite)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace fxt
