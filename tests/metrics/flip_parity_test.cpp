// FLIP parity: our LDR-FLIP against NVIDIA's flip-evaluator 1.7 (PyPI, installed into
// build/pyenv by tools/bootstrap.sh --tests) on varied 8-bit sRGB PNG pairs. The mean must agree to
// 1e-3; the per-pixel maps loosely (both are float pipelines written independently).
// A missing evaluator fails the test: CI bootstraps it, so absence is a broken setup.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "core/image_io.h"
#include "metrics/channel_set.h"
#include "metrics/flip.h"
#include "support/temp_dir.h"
#include "synthetic.h"

namespace fxt::metrics::flip_parity_test {
namespace {

namespace fs = std::filesystem;
using fxt::testing::Rng;

// An 8-bit sRGB image: each value is a code k / 255, exactly what the PNG holds.
struct LdrImage {
  Image codes;
  std::vector<std::string> channels;
};

double quantize(double encoded) {
  return std::round(std::clamp(encoded, 0.0, 1.0) * 255.0) / 255.0;
}

LdrImage ldrImage(int w, int h, bool grey, const std::function<dvec3(int, int)>& encoded) {
  LdrImage out{Image(w, h),
               grey ? std::vector<std::string>{"Y"} : std::vector<std::string>{"R", "G", "B"}};
  for (const auto& name : out.channels) out.codes.addChannel(name);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const dvec3 v = encoded(x, y);
      for (std::size_t c = 0; c < out.channels.size(); ++c) {
        out.codes.channel(out.channels[c])[out.codes.index(x, y)] =
            static_cast<float>(quantize(v[static_cast<int>(c)]));
      }
    }
  }
  return out;
}

// core's writePng encodes linear values: hand it the linear value of each code, which it
// encodes back to the same code (checked in EightBitCodesSurviveThePng).
void writeLdrPng(const LdrImage& image, const fs::path& path) {
  Image linear(image.codes.width(), image.codes.height());
  for (const auto& name : image.channels) {
    auto dst = linear.addChannel(name);
    const auto src = image.codes.channel(name);
    for (std::size_t i = 0; i < src.size(); ++i) dst[i] = srgbToLinear(src[i]);
  }
  writePng(linear, image.channels, path);
}

struct Pair {
  std::string name;
  LdrImage reference, test;
};

constexpr int kW = 160, kH = 120;

dvec3 gradient(int x, int y) {
  return {double(x) / kW, double(y) / kH, 0.5 + 0.3 * std::sin(0.07 * (x + 2 * y))};
}

dvec3 pattern(int x, int y) {
  const bool check = ((x / 8) + (y / 8)) % 2 == 0;
  const double r = std::hypot(x - 100.0, y - 60.0);
  if (r < 25.0) return {0.9, 0.8, 0.2};
  return check ? dvec3(0.15, 0.35, 0.7) : dvec3(0.85, 0.9, 0.95);
}

dvec3 bars(int x, int y) {
  const bool bar =
      (x / 5) % 3 == 0 || (y > 40 && y < 46) || (x > 100 && x < 140 && y > 70 && y < 74);
  return bar ? dvec3(0.05, 0.05, 0.1) : dvec3(0.95, 0.92, 0.85);
}

// AO-like: a floor meeting a wall (a crease darkening toward x = 0) and a blob's contact shadow.
double aoLike(int x, int y) {
  const double crease = 1.0 - 0.55 * std::exp(-x / 18.0);
  const double blob = 1.0 - 0.6 * std::exp(-std::pow(std::hypot(x - 105.0, y - 70.0) / 22.0, 2.0));
  return crease * blob;
}

std::vector<Pair> pairs() {
  std::vector<Pair> out;
  {
    Rng rng(7);
    out.push_back(
        {"noise", ldrImage(kW, kH, false, gradient), ldrImage(kW, kH, false, [&](int x, int y) {
           const dvec3 v = gradient(x, y);
           return v + 0.06 * dvec3(rng.normal(), rng.normal(), rng.normal());
         })});
  }
  out.push_back(
      {"blur", ldrImage(kW, kH, false, pattern), ldrImage(kW, kH, false, [](int x, int y) {
         dvec3 sum(0.0);
         for (int dy = -2; dy <= 2; ++dy)
           for (int dx = -2; dx <= 2; ++dx)
             sum += pattern(std::clamp(x + dx, 0, kW - 1), std::clamp(y + dy, 0, kH - 1));
         return sum / 25.0;
       })});
  out.push_back(
      {"color-shift", ldrImage(kW, kH, false, pattern), ldrImage(kW, kH, false, [](int x, int y) {
         const dvec3 v = pattern(x, y);
         return dvec3(1.15 * v.x, v.y, v.z - 0.08);
       })});
  out.push_back({"edge-shift", ldrImage(kW, kH, false, bars),
                 ldrImage(kW, kH, false, [](int x, int y) { return bars(x - 1, y - 1); })});
  {
    Rng rng(11);
    out.push_back({"ao-like",
                   ldrImage(kW, kH, true, [](int x, int y) { return dvec3(aoLike(x, y)); }),
                   ldrImage(kW, kH, true, [&](int x, int y) {
                     // A screen-space estimate: too dark in the crease, noisy, banded.
                     const double v = std::pow(aoLike(x, y), 1.3) + 0.04 * rng.normal();
                     return dvec3(std::floor(v * 24.0) / 24.0);
                   })});
  }
  // The two colours that define c_max: FLIP is 1 by construction.
  out.push_back({"green-blue", ldrImage(kW, kH, false, [](int, int) { return dvec3(0, 1, 0); }),
                 ldrImage(kW, kH, false, [](int, int) { return dvec3(0, 0, 1); })});
  return out;
}

fs::path evaluatorPython() {
  if (const char* env = std::getenv("FXTRUTH_FLIP_PYTHON")) return env;
  return FXTRUTH_FLIP_PYTHON;
}

struct EvaluatorOutput {
  double mean = 0.0, ppd = 0.0;
  int width = 0, height = 0;
  std::string version;
  std::vector<float> map;
};

EvaluatorOutput runEvaluator(const fs::path& ref, const fs::path& test, const fs::path& prefix) {
  const fs::path python = evaluatorPython();
  const fs::path log = prefix.string() + ".log";
  const std::string command = "\"" + python.string() + "\" \"" + std::string(FXTRUTH_FLIP_SCRIPT) +
                              "\" \"" + ref.string() + "\" \"" + test.string() + "\" \"" +
                              prefix.string() + "\" > \"" + log.string() + "\" 2>&1";
  const int status = std::system(command.c_str());
  if (status != 0) {
    std::ifstream in(log);
    std::stringstream text;
    text << in.rdbuf();
    ADD_FAILURE() << "flip-evaluator failed (status " << status << "): " << command << "\n"
                  << text.str();
    return {};
  }
  EvaluatorOutput out;
  std::ifstream txt(prefix.string() + ".txt");
  txt >> out.mean >> out.ppd >> out.width >> out.height >> out.version;
  out.map.resize(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height));
  std::ifstream bin(prefix.string() + ".f32", std::ios::binary);
  bin.read(reinterpret_cast<char*>(out.map.data()),
           static_cast<std::streamsize>(out.map.size() * sizeof(float)));
  EXPECT_TRUE(bin.good()) << "short map file " << prefix << ".f32";
  return out;
}

TEST(FlipParity, EightBitCodesSurviveThePng) {
  // writeLdrPng relies on linearToSrgb(srgbToLinear(k / 255)) rounding back to k.
  for (int k = 0; k <= 255; ++k) {
    const float code = static_cast<float>(k) / 255.0f;
    EXPECT_EQ(std::lround(linearToSrgb(srgbToLinear(code)) * 255.0f), k);
  }
}

TEST(FlipParity, MatchesNvidiaFlipEvaluator) {
  const fs::path python = evaluatorPython();
  ASSERT_TRUE(fs::exists(python))
      << "flip-evaluator's Python is missing at " << python
      << ": run tools/bootstrap.sh --tests (it installs flip-evaluator 1.7 into build/pyenv), or point "
         "FXTRUTH_FLIP_PYTHON at a Python that has it";
  testing::TempDir dir;
  const FlipSettings settings{pixelsPerDegree(ViewingConditions{}), ColorEncoding::kSrgb};
  for (const Pair& pair : pairs()) {
    SCOPED_TRACE(pair.name);
    const fs::path refPng = dir / (pair.name + ".reference.png");
    const fs::path testPng = dir / (pair.name + ".test.png");
    writeLdrPng(pair.reference, refPng);
    writeLdrPng(pair.test, testPng);
    const EvaluatorOutput nv = runEvaluator(refPng, testPng, dir / pair.name);
    ASSERT_EQ(nv.version, "1.7");
    ASSERT_EQ(nv.width, kW);
    ASSERT_EQ(nv.height, kH);
    // Its default viewing conditions are ours (it reports ppd as a float32).
    EXPECT_NEAR(nv.ppd, settings.pixelsPerDegree, 1e-5);

    const FlipResult ours = flip(channelSet(pair.reference.codes, pair.reference.channels),
                                 channelSet(pair.test.codes, pair.test.channels), settings);
    double maxDiff = 0.0;
    std::size_t at = 0;
    for (std::size_t i = 0; i < ours.map.size(); ++i) {
      const double d = std::abs(static_cast<double>(ours.map[i]) - nv.map[i]);
      if (d > maxDiff) maxDiff = d, at = i;
    }
    std::cout << std::setprecision(6) << "[ measured ] FLIP " << pair.name << ": ours " << ours.mean
              << ", flip-evaluator " << nv.mean << std::setprecision(2) << std::scientific
              << ", mean diff " << ours.mean - nv.mean << ", max per-pixel diff " << maxDiff
              << std::defaultfloat << " at (" << at % kW << ", " << at / kW << ")\n";
    EXPECT_NEAR(ours.mean, nv.mean, 1e-3);
    // Loosely per pixel: 1e-3 is 10x the largest difference seen (docs/metrics.md).
    EXPECT_LT(maxDiff, 1e-3);
  }
}

}  // namespace
}  // namespace fxt::metrics::flip_parity_test
