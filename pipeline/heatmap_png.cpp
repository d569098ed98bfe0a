#include "pipeline/heatmap_png.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/image.h"
#include "core/image_io.h"

namespace fxt {

namespace fs = std::filesystem;

namespace {

// Control points sampled from matplotlib's magma (van der Walt and Smith 2015), sRGB,
// interpolated linearly: perceptually ordered, readable in grey.
constexpr std::array<std::array<float, 3>, 9> kMagma = {{{0.001f, 0.000f, 0.014f},
                                                         {0.078f, 0.054f, 0.212f},
                                                         {0.232f, 0.060f, 0.437f},
                                                         {0.390f, 0.100f, 0.502f},
                                                         {0.550f, 0.161f, 0.506f},
                                                         {0.716f, 0.215f, 0.475f},
                                                         {0.868f, 0.288f, 0.409f},
                                                         {0.967f, 0.439f, 0.360f},
                                                         {0.987f, 0.991f, 0.750f}}};

}  // namespace

std::array<float, 3> magma(double t) {
  t = std::clamp(t, 0.0, 1.0) * (kMagma.size() - 1);
  const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(t), kMagma.size() - 2);
  const float f = static_cast<float>(t - double(i));
  std::array<float, 3> c{};
  for (int k = 0; k < 3; ++k) c[k] = kMagma[i][k] + f * (kMagma[i + 1][k] - kMagma[i][k]);
  return c;
}

// The values as a magma heatmap over [0, max], a colorbar of max(4, h/12) rows under it,
// masked pixels grey.
void writeHeatmapPng(std::span<const float> d, int w, int h, double maxValue, const std::string& what,
                     const fs::path& path) {
  FXT_CHECK(d.size() == static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  const int bar = std::max(4, h / 12);
  Image png(w, h + bar);
  auto r = png.addChannel("R"), g = png.addChannel("G"), b = png.addChannel("B");
  const auto put = [&](std::size_t i, std::array<float, 3> srgb) {
    r[i] = srgbToLinear(srgb[0]), g[i] = srgbToLinear(srgb[1]), b[i] = srgbToLinear(srgb[2]);
  };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
      put(png.index(x, y), std::isfinite(d[i]) ? magma(maxValue > 0 ? d[i] / maxValue : 0.0)
                                               : std::array<float, 3>{0.5f, 0.5f, 0.5f});
    }
  }
  for (int y = h; y < h + bar; ++y) {
    for (int x = 0; x < w; ++x) put(png.index(x, y), magma(w > 1 ? double(x) / (w - 1) : 0.0));
  }
  png.metadata()["fxtruth.heatmap"] = fmt::format("{}, 0 (left of the bar) to {} (right)", what, maxValue);
  writePng(png, {"R", "G", "B"}, path);
}

}  // namespace fxt
