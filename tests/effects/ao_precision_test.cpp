// Float against double: the float twin (bit-identical to the shaders, see ao_parity_test.cpp)
// against the same passes in double from the same stored inputs, on inputs that are hard for
// float: the hard-cases scene (4 km from the origin, a grazing floor to the horizon, near 0.05,
// far 10000) and a ground plane running out to 5 km, each as linear float depth, D24 and D32F,
// standard and reversed z. What differs is float arithmetic alone (the format's own rounding
// is in the stored input both twins read), so this is the float error the port adds.
//
// Bounds (docs/effects-ao.md, "Float error"):
//  - camera-space z, per pixel: |z_f - z_d| / z_d <= 4 * 2^-24 * (1 + z_d / near) for standard
//    device depth, and <= 4 * 2^-24 for reversed z and linear. Standard z computes near / (1 - d k)
//    with 1 - d k ~ near / z: the two roundings of d k (and k's own) are 2^-24 of ~1, relative
//    2^-24 z / near of the difference; reversed z, d k + near / far, has no cancellation.
//  - visibility: the z error moves the tap points and the screen radius by that much, which
//    moves V smoothly by ~1e-7 (measured worst 8e-7); but a tap whose texel (floor(off + 1/2))
//    or radius test falls the other way in float moves V by up to 1 / taps, so the bound is on
//    the mean |dV| <= 1e-5 and on the share of pixels off by more than 1e-4, <= 0.5% (none on
//    these inputs: where z's error is large the disk is under a pixel, and where the disk is
//    large z is nearly exact).
#include <gtest/gtest.h>

#include <cmath>

#include "ao_test_support.h"
#include "effects/ao/ao_twin.h"

namespace fxt::ao_precision_test {
namespace {

struct Case {
  const char* name;
  DepthFormat format;
  bool reversed;
};

constexpr Case kCases[] = {
    {"linear", DepthFormat::Linear, false},    {"d24", DepthFormat::D24, false},
    {"d24-reversed", DepthFormat::D24, true},  {"d32f", DepthFormat::D32F, false},
    {"d32f-reversed", DepthFormat::D32F, true},
};

struct FloatError {
  double worstZ = 0.0;        // the largest |z_f - z_d| / z_d over surface pixels
  double worstZOverBound = 0.0;
  double worstV = 0.0;        // the largest |V_f - V_d|
  double meanV = 0.0;
  double shareOver = 0.0;     // pixels with |V_f - V_d| > 1e-4
  double farthest = 0.0;
};

FloatError measure(const AoEffectInputs& in, const AoEffectSettings& s) {
  const AoEffectParams p = resolveAoEffect(s, in.camera, in.width(), in.height());
  const AoStoredInputs stored = storeAoInputs(in, s);
  const auto f = AoEffectTwin<float>(p).run(stored);
  const auto d = AoEffectTwin<double>(p).run(stored);
  const bool standard = s.depthFormat != DepthFormat::Linear && !s.reversedZ;
  FloatError e;
  std::size_t surface = 0, over = 0;
  for (int y = 0; y < in.height(); ++y) {
    for (int x = 0; x < in.width(); ++x) {
      const double zd = d.atlas.at(x, y);
      if (zd >= shader::kAoSkyDepth) continue;
      ++surface;
      e.farthest = std::max(e.farthest, zd);
      const double rel = std::abs(double(f.atlas.at(x, y)) - zd) / zd;
      const double bound = 4.0 * 0x1p-24 * (standard ? 1.0 + zd / in.camera.nearPlane : 1.0);
      e.worstZ = std::max(e.worstZ, rel);
      e.worstZOverBound = std::max(e.worstZOverBound, rel / bound);
      const double dv = std::abs(double(f.visibility.at(x, y)) - d.visibility.at(x, y));
      e.worstV = std::max(e.worstV, dv);
      e.meanV += dv;
      over += dv > 1e-4;
    }
  }
  e.meanV /= static_cast<double>(surface);
  e.shareOver = static_cast<double>(over) / static_cast<double>(surface);
  return e;
}

// A ground plane 1.7 m below a level camera, falling away by 6 mm per meter so that the row
// just under the horizon sees it ~4 km out (sky past 5 km).
AoEffectInputs groundToTheHorizon(int w, int h) {
  AoCamera camera;
  camera.nearPlane = 0.05;
  camera.farPlane = 10000.0;
  const testing::AoField plane = testing::planeField({0.0, -1.7, 0.0}, glm::normalize(glm::dvec3(0.0, 1.0, -0.006)), camera, w, h);
  testing::AoField f = plane;
  f.depth = [plane](int x, int y) {
    const float z = plane.depth(x, y);
    return z <= 5000.0f ? z : std::numeric_limits<float>::infinity();
  };
  return testing::syntheticAoInputs(w, h, f, camera);
}

TEST(AoFloatError, FloatTracksDoubleOnHardInputsWithinTheStatedBounds) {
  const AoEffectInputs scene = testing::sceneAoInputs("hard-cases", 160, 90);
  const AoEffectInputs ground = groundToTheHorizon(160, 90);
  for (const auto* tier : {&kAoCurrentGen, &kAoDx11}) {
    for (const auto& [inputName, in] : {std::pair{"hard-cases", &scene}, std::pair{"ground", &ground}}) {
      for (const Case& c : kCases) {
        AoEffectSettings s = *tier;
        s.depthFormat = c.format;
        s.reversedZ = c.reversed;
        const FloatError e = measure(*in, s);
        const std::string key = fmt::format("{}.{}.{}", tier->name, inputName, c.name);
        std::printf("%-36s z rel %.2e (%.2f of bound, farthest %.0f)  V worst %.2e mean %.2e >1e-4 %.3f%%\n",
                    key.c_str(), e.worstZ, e.worstZOverBound, e.farthest, e.worstV, e.meanV,
                    100.0 * e.shareOver);
        RecordProperty(key + ".z_rel_worst", fmt::format("{:.3e}", e.worstZ));
        RecordProperty(key + ".v_worst", fmt::format("{:.3e}", e.worstV));
        RecordProperty(key + ".v_mean", fmt::format("{:.3e}", e.meanV));
        EXPECT_LE(e.worstZOverBound, 1.0) << key;
        EXPECT_LE(e.meanV, 1e-5) << key;
        EXPECT_LE(e.shareOver, 0.005) << key;
        EXPECT_GT(e.farthest, 4000.0) << key << ": the input must reach far for this to test anything";
      }
    }
  }
}

}  // namespace
}  // namespace fxt::ao_precision_test
