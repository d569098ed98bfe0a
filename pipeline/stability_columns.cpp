#include "pipeline/stability_columns.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "effects/ao/ao_twin.h"
#include "effects/motionblur/motion_blur_twin.h"

namespace fxt {

namespace {

// Running max and rms of |float - double|, non-finite doubles counted apart.
struct Deviation {
  double max = 0.0;
  double sumSquares = 0.0;
  std::int64_t pixels = 0;
  std::int64_t nonFinite = 0;

  void add(double f, double d) {
    if (!std::isfinite(d) || !std::isfinite(f)) {
      ++nonFinite;
      return;
    }
    const double e = std::abs(f - d);
    max = std::max(max, e);
    sumSquares += e * e;
  }
  void write(ResultRow& row, std::int64_t compared) const {
    row.set("fp.max", max);
    row.set("fp.rms", compared > 0 ? std::sqrt(sumSquares / double(compared)) : 0.0);
    row.set("fp.pixels", compared).set("fp.nonfinite", nonFinite);
  }
};

}  // namespace

void addAoStabilityColumns(ResultRow& row, const AoEffectInputs& inputs, const AoEffectSettings& settings,
                           const AoEffectRun& run) {
  const AoStoredInputs stored = storeAoInputs(inputs, settings);
  const AoTwinImages<double> d = AoEffectTwin<double>(run.params).run(stored);
  Deviation dev;
  std::int64_t outOfRange = 0;
  for (int y = 0; y < run.visibility.height; ++y) {
    for (int x = 0; x < run.visibility.width; ++x) {
      const float v = run.visibility.at(x, y);
      if (std::isfinite(v) && (v < 0.0f || v > 1.0f)) ++outOfRange;
      const bool surface = run.mask.at(x, y) > 0.5f || d.atlas.at(x, y) < shader::kAoSkyDepth;
      if (!surface) continue;
      ++dev.pixels;
      dev.add(v, d.visibility.at(x, y));
    }
  }
  dev.write(row, dev.pixels - dev.nonFinite);
  row.set("output.out_of_range", outOfRange);
}

void addMotionBlurStabilityColumns(ResultRow& row, const MotionBlurInputs& inputs, const MotionBlurRun& run) {
  const MotionBlurTwinImages<double> d = MotionBlurTwin<double>(run.params).run(inputs);
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(std::numeric_limits<float>::lowest());
  for (const auto& c : inputs.color.texels) {
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(c[k])) continue;  // the shader reads these as 0 (its input policy)
      lo[k] = std::min(lo[k], c[k]);
      hi[k] = std::max(hi[k], c[k]);
    }
  }
  for (int k = 0; k < 3; ++k) {
    lo[k] = std::min(lo[k], 0.0f);  // a replaced input reads as 0
    hi[k] = std::max(hi[k], 0.0f);
  }
  Deviation dev;
  std::int64_t outOfRange = 0;
  for (std::size_t i = 0; i < run.output.texels.size(); ++i) {
    const auto& f = run.output.texels[i];
    ++dev.pixels;
    bool bad = false;
    for (int k = 0; k < 3; ++k) {
      // A weighted mean of floats may pass its extremes by a few roundings of their size.
      const double slack = 8.0 * 0x1p-24 * std::max(std::abs(double(lo[k])), std::abs(double(hi[k])));
      bad = bad || (std::isfinite(f[k]) && (f[k] < lo[k] - slack || f[k] > hi[k] + slack));
      dev.add(f[k], d.output.texels[i][k]);
    }
    outOfRange += bad;
  }
  // Channels were added one by one: the rms is per channel value.
  dev.write(row, 3 * dev.pixels - dev.nonFinite);
  row.set("output.out_of_range", outOfRange);
}

void addTruthHealthColumns(ResultRow& row, const Image& truth, const std::vector<const char*>& channels,
                           const std::vector<const char*>& stderrChannels, const char* samplesChannel) {
  const auto samples = truth.channel(samplesChannel);
  std::vector<std::vector<float>> values;
  for (const char* c : channels) values.emplace_back(truth.channel(c).begin(), truth.channel(c).end());
  for (const char* c : stderrChannels) values.emplace_back(truth.channel(c).begin(), truth.channel(c).end());
  std::int64_t bad = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (!(samples[i] > 0.0f)) continue;  // sky: no value by design
    bool finite = true;
    for (const auto& v : values) finite = finite && std::isfinite(v[i]);
    bad += !finite;
  }
  row.set("gt.nonfinite", bad);
}

std::int64_t outOfRangeCount(const ResultRow& row) {
  const auto v = row.number("output.out_of_range");
  return v && std::isfinite(*v) ? static_cast<std::int64_t>(*v) : 0;
}

}  // namespace fxt
