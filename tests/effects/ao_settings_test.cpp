// The AO's host side without a device: tiers as the seed's table gives them, settings
// validation naming the value, the spiral-turn rule (taps never line up), the kernel tables, the
// depth mip atlas layout, the production formats (device depth, D24 steps, octahedral normals),
// and the inputs' camera-space normals and health counts.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/error.h"
#include "effects/ao/ao_inputs.h"
#include "effects/ao/ao_math.h"
#include "effects/ao/ao_params.h"
#include "effects/ao/production_formats.h"

namespace fxt::ao_settings_test {
namespace {

using ::testing::HasSubstr;

template <typename Fn>
std::string errorOf(Fn fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(AoSettings, TiersAreTheSeedsTable) {
  EXPECT_EQ(kAoCurrentGen.taps, 4);
  EXPECT_TRUE(kAoCurrentGen.mirroredTaps);
  EXPECT_EQ(kAoCurrentGen.pixelClamp, 20.0);
  EXPECT_EQ(kAoCurrentGen.mipLevels, 1);  // full resolution
  EXPECT_TRUE(kAoCurrentGen.randomRotation);
  EXPECT_EQ(kAoDx11.taps, 9);
  EXPECT_FALSE(kAoDx11.mirroredTaps);
  EXPECT_FALSE(kAoDx11.pixelClamp.has_value());  // no clamp
  EXPECT_GT(kAoDx11.mipLevels, 1);               // depth mips
  for (const auto* tier : {&kAoCurrentGen, &kAoDx11}) {
    EXPECT_EQ(tier->depthFormat, DepthFormat::Linear) << "emulation is off by default";
    EXPECT_EQ(tier->normalEncoding, NormalEncoding::Float);
    EXPECT_NO_THROW(validate(*tier));
    EXPECT_EQ(&aoTier(tier->name), tier);
  }
  EXPECT_THAT(errorOf([] { (void)aoTier("ps5"); }), HasSubstr("current-gen, dx11"));
}

TEST(AoSettings, ValidationNamesTheFieldAndValue) {
  const auto check = [](void (*edit)(AoEffectSettings&), const char* expected) {
    AoEffectSettings s = kAoDx11;
    edit(s);
    EXPECT_THAT(errorOf([&] { validate(s); }), HasSubstr(expected));
  };
  check([](AoEffectSettings& s) { s.taps = 0; }, "taps: 0");
  check([](AoEffectSettings& s) { s.taps = 65; }, "taps: 65");
  check([](AoEffectSettings& s) { s.mirroredTaps = true; }, "taps: 9 must be even");
  check([](AoEffectSettings& s) { s.radius = 0.0; }, "radius: 0");
  check([](AoEffectSettings& s) { s.radius = std::numeric_limits<double>::quiet_NaN(); }, "radius: nan");
  check([](AoEffectSettings& s) { s.pixelClamp = 0.5; }, "pixel_clamp: 0.5");
  check([](AoEffectSettings& s) { s.bias = 1.0; }, "bias: 1");
  check([](AoEffectSettings& s) { s.intensity = -1.0; }, "intensity: -1");
  check([](AoEffectSettings& s) { s.spiralTurns = 0.0; }, "spiral_turns: 0");
  check([](AoEffectSettings& s) { s.mipLevels = 17; }, "mip_levels: 17");
  check([](AoEffectSettings& s) { s.blurRadius = 17; }, "blur_radius: 17");
  check([](AoEffectSettings& s) { s.blurDepthSensitivity = -2.0; }, "blur_depth_sensitivity: -2");
  check([](AoEffectSettings& s) { s.reversedZ = true; }, "reversed_z needs a device depth_format");
  EXPECT_THAT(errorOf([] { (void)parseFalloff("hbao"); }), HasSubstr("seed, alchemy, sao"));
  EXPECT_THAT(errorOf([] { (void)parseDepthFormat("d16"); }), HasSubstr("linear, d24, d32f"));
}

TEST(AoSettings, ResolveChecksSizeAndCapsTheMipLevels) {
  const AoCamera camera;
  EXPECT_THAT(errorOf([&] { (void)resolveAoEffect(kAoDx11, camera, 0, 10); }), HasSubstr("0x10"));
  AoCamera bad = camera;
  bad.fovYDegrees = 180.0;
  EXPECT_THAT(errorOf([&] { (void)resolveAoEffect(kAoDx11, bad, 8, 8); }), HasSubstr("fov_y: 180"));
  bad = camera;
  bad.nearPlane = 2000.0;
  EXPECT_THAT(errorOf([&] { (void)resolveAoEffect(kAoDx11, bad, 8, 8); }), HasSubstr("near 2000"));

  EXPECT_EQ(resolveAoEffect(kAoDx11, camera, 1, 1).constants.mipLevels, 1);
  EXPECT_EQ(resolveAoEffect(kAoDx11, camera, 5, 3).constants.mipLevels, 3);  // 5, 2, 1 wide
  EXPECT_EQ(resolveAoEffect(kAoDx11, camera, 1280, 720).constants.mipLevels, 6);
  const auto p = resolveAoEffect(kAoCurrentGen, camera, 640, 360);
  EXPECT_DOUBLE_EQ(p.exact.projScale, 180.0 / std::tan(std::numbers::pi / 6.0));
  EXPECT_EQ(p.constants.maxDiskRadius, 20.0f);
  // V = 1 - intensity * normalization * sum / taps, folded into one constant.
  EXPECT_DOUBLE_EQ(p.exact.aoScale, 1.0 / 4.0);
}

// The angles of the spiral's positions, as fractions of the range that counts.
std::vector<double> stratifiedAngles(int positions, bool mirrored, double turns) {
  std::vector<double> a;
  for (int i = 0; i < positions; ++i) {
    const double turnsAt = turns * (i + 0.5) / positions;  // in full turns
    const double inRange = mirrored ? 2.0 * turnsAt : turnsAt;
    a.push_back(inRange - std::floor(inRange));
  }
  std::sort(a.begin(), a.end());
  return a;
}

TEST(AoSpiral, AutomaticTurnsNeverLineTapsUp) {
  for (const bool mirrored : {false, true}) {
    for (int n = 1; n <= 64; ++n) {
      const double turns = aoSpiralTurns(n, mirrored);
      const auto a = stratifiedAngles(n, mirrored, turns);
      // Evenly spread: consecutive sorted angles exactly 1/n apart (no two taps share a direction).
      for (int i = 1; i < n; ++i) {
        ASSERT_NEAR(a[static_cast<std::size_t>(i)] - a[static_cast<std::size_t>(i - 1)], 1.0 / n, 1e-9)
            << n << " positions, mirrored " << mirrored << ", turns " << turns;
      }
    }
  }
  // The tiers: 2 mirrored positions at right angles; 9 plain ones with 4 turns (step 4/9, the
  // coprime fraction nearest the golden 0.382 / 0.618).
  EXPECT_EQ(aoSpiralTurns(2, true), 0.5);
  EXPECT_EQ(aoSpiralTurns(9, false), 4.0);
  // A turn count that lines taps up is the user's to set: 7 turns of 7 taps put all at one angle.
  const auto lined = stratifiedAngles(7, false, 7.0);
  EXPECT_NEAR(lined.front(), lined.back(), 1e-9);
}

TEST(AoKernel, TablesAreUnitDirectionsAndStratifiedRotations) {
  for (const auto* tier : {&kAoCurrentGen, &kAoDx11}) {
    const AoKernel k = aoKernel(*tier);
    ASSERT_EQ(k.tapAlpha.size(), static_cast<std::size_t>(aoSpiralPositions(*tier)));
    for (std::size_t i = 0; i < k.tapAlpha.size(); ++i) {
      EXPECT_NEAR(glm::length(k.tapDirections[i]), 1.0, 1e-15);
      EXPECT_GT(k.tapAlpha[i], 0.0);
      EXPECT_LT(k.tapAlpha[i], 1.0);
    }
    const double range = tier->mirroredTaps ? std::numbers::pi : 2.0 * std::numbers::pi;
    for (int row = 0; row < 4; ++row) {
      // Each row and each column of the 4 x 4 tile: one angle from each quarter of the range.
      std::vector<int> rowQuarters, columnQuarters;
      for (int i = 0; i < 4; ++i) {
        for (auto [cell, quarters] : {std::pair{4 * row + i, &rowQuarters}, std::pair{4 * i + row, &columnQuarters}}) {
          const glm::dvec2 r = k.rotations[static_cast<std::size_t>(cell)];
          EXPECT_NEAR(glm::length(r), 1.0, 1e-15);
          double angle = std::atan2(r.y, r.x);
          if (angle < 0.0) angle += 2.0 * std::numbers::pi;
          quarters->push_back(static_cast<int>(angle / (range / 4.0)));
        }
      }
      std::sort(rowQuarters.begin(), rowQuarters.end());
      std::sort(columnQuarters.begin(), columnQuarters.end());
      EXPECT_EQ(rowQuarters, (std::vector<int>{0, 1, 2, 3})) << tier->name << " row " << row;
      EXPECT_EQ(columnQuarters, (std::vector<int>{0, 1, 2, 3})) << tier->name << " column " << row;
    }
    ASSERT_EQ(k.blurWeights.size(), static_cast<std::size_t>(tier->blurRadius + 1));
    EXPECT_EQ(k.blurWeights[0], 1.0);
    for (std::size_t r = 1; r < k.blurWeights.size(); ++r) EXPECT_LT(k.blurWeights[r], k.blurWeights[r - 1]);
  }
}

TEST(AoMath, MipLevelAtZeroDistanceIsLevelZeroWithoutLog2OfZero) {
  AoEffectParams p = resolveAoEffect(kAoDx11, AoCamera{}, 1280, 720);
  const aomath::Constants<float> c(p);
  EXPECT_EQ(aomath::findMSB(0), -1);
  EXPECT_EQ(aomath::mipLevelFor(0.0f, c), 0);
  EXPECT_EQ(aomath::mipLevelFor(0.999f, c), 0);
  EXPECT_EQ(aomath::mipLevelFor(15.9f, c), 0);   // log2 < q + 1 = 4
  EXPECT_EQ(aomath::mipLevelFor(16.0f, c), 1);
  EXPECT_EQ(aomath::mipLevelFor(100.0f, c), 3);  // floor(log2 100) = 6, minus q = 3
  EXPECT_EQ(aomath::mipLevelFor(shader::kAoMaxDiskRadius, c), c.mipLevels - 1);
}

TEST(DepthMipAtlas, LevelsAreDisjointAndInside) {
  for (auto [w, h] : {std::pair{1, 1}, {2, 1}, {1, 9}, {7, 5}, {97, 53}, {1280, 720}}) {
    const int levels = maxDepthMipLevels(w, h);
    EXPECT_EQ(levels, static_cast<int>(std::floor(std::log2(std::max(w, h)))) + 1);
    const DepthMipAtlas a = depthMipAtlas(w, h, levels);
    std::vector<int> owner(static_cast<std::size_t>(a.width * a.height), -1);
    for (int m = 0; m < levels; ++m) {
      const MipRect& r = a.levels[static_cast<std::size_t>(m)];
      EXPECT_EQ(r.width, std::max(1, w >> m));
      EXPECT_EQ(r.height, std::max(1, h >> m));
      for (int y = r.y; y < r.y + r.height; ++y) {
        for (int x = r.x; x < r.x + r.width; ++x) {
          ASSERT_TRUE(x < a.width && y < a.height) << w << "x" << h << " level " << m;
          int& o = owner[static_cast<std::size_t>(y * a.width + x)];
          ASSERT_EQ(o, -1) << "levels " << o << " and " << m << " overlap at " << x << "," << y;
          o = m;
        }
      }
    }
  }
}

TEST(ProductionFormats, DeviceDepthMapsNearAndFarToTheEnds) {
  const double n = 0.05, f = 500.0;
  EXPECT_EQ(deviceDepth(n, n, f, false), 0.0);
  EXPECT_DOUBLE_EQ(deviceDepth(f, n, f, false), 1.0);
  EXPECT_DOUBLE_EQ(deviceDepth(n, n, f, true), 1.0);
  EXPECT_EQ(deviceDepth(f, n, f, true), 0.0);
  EXPECT_EQ(deviceDepth(0.001, n, f, false), 0.0);  // clamped to near
  for (double z : {0.1, 1.0, 10.0, 100.0}) {
    const double d = deviceDepth(z, n, f, false);
    EXPECT_NEAR(n / (1.0 - d * (1.0 - n / f)), z, 1e-12 * z) << "standard z round trip";
    const double r = deviceDepth(z, n, f, true);
    EXPECT_NEAR(n / (r * (1.0 - n / f) + n / f), z, 1e-12 * z) << "reversed z round trip";
  }
  // D24 keeps one of 2^24 - 1 steps; D32F the nearest float.
  for (double d : {0.0, 1e-7, 0.3, 0.999999, 1.0}) {
    const double steps = double(storedDepth(d, DepthFormat::D24)) * 16777215.0;
    EXPECT_NEAR(steps, std::nearbyint(steps), 2.0) << d;
    EXPECT_LE(std::abs(double(storedDepth(d, DepthFormat::D24)) - d), 0.5 / 16777215.0 + 1e-7) << d;
    EXPECT_EQ(storedDepth(d, DepthFormat::D32F), static_cast<float>(d));
  }
}

TEST(ProductionFormats, OctahedralNormalsKeepDirectionToAboutADegree) {
  using aomath::octahedralDecode;
  double worst = 0.0;
  for (int i = 0; i < 4000; ++i) {
    // A spherical Fibonacci set: every direction, both hemispheres, the seams included.
    const double z = 1.0 - (2.0 * i + 1.0) / 4000.0;
    const double phi = i * std::numbers::pi * (3.0 - std::sqrt(5.0));
    const glm::dvec3 n(std::sqrt(1.0 - z * z) * std::cos(phi), std::sqrt(1.0 - z * z) * std::sin(phi), z);
    const glm::dvec3 back(octahedralDecode(glm::dvec2(octahedralEncode8(n))));
    worst = std::max(worst, std::acos(std::clamp(glm::dot(n, back), -1.0, 1.0)));
  }
  // 8-bit octahedral: the worst over 200,000 directions is 0.0164 rad (0.94 degrees), on the
  // folded lower half; half a step of 2/255 in the square is 0.0039 before the map's stretch.
  EXPECT_LT(worst, 0.02);
  EXPECT_GT(worst, 0.001) << "8 bits cannot be this exact: is the quantization applied?";
  EXPECT_EQ(octahedralEncode8(glm::dvec3(0.0)), glm::vec2(0.5f, 0.5f));  // reads (0, 0, 1)
  EXPECT_EQ(octahedralEncode8(glm::dvec3(std::numeric_limits<double>::quiet_NaN())), glm::vec2(0.5f, 0.5f));
}

TEST(AoInputs, NormalsTurnIntoCameraSpaceAndBadValuesAreCounted) {
  // A camera at the origin turned 90 degrees to the left: it looks down world -x.
  const glm::dmat4 cameraToWorld = glm::rotate(glm::dmat4(1.0), std::numbers::pi / 2, glm::dvec3(0, 1, 0));
  const AoCamera camera = aoCamera(cameraToWorld, 60.0, 0.1, 100.0);
  Image g(3, 1);
  g.addChannel(aochannels::kDepth, 2.0f);
  g.addChannel(aochannels::kNormal[0], 1.0f);  // world +x: towards this camera
  g.addChannel(aochannels::kNormal[1], 0.0f);
  g.addChannel(aochannels::kNormal[2], 0.0f);
  g.channel(aochannels::kNormal[0])[1] = 0.0f;  // a zero normal
  g.channel(aochannels::kDepth)[2] = std::numeric_limits<float>::quiet_NaN();
  const AoEffectInputs in = aoEffectInputs(g, camera);
  EXPECT_NEAR(in.normals.at(0, 0).z, 1.0f, 1e-6f);
  EXPECT_NEAR(in.normals.at(0, 0).x, 0.0f, 1e-6f);

  AoEffectSettings s = kAoDx11;
  s.depthFormat = DepthFormat::D24;
  const AoStoredInputs stored = storeAoInputs(in, s);
  EXPECT_EQ(stored.health.badNormals, 1u);
  EXPECT_EQ(stored.health.badDepth, 1u);
  EXPECT_EQ(stored.depth.at(2, 0), 1.0f) << "NaN depth stores the clear value (sky)";
  EXPECT_THAT(stored.health.describe(), HasSubstr("1 zero or non-finite normals"));

  Image missing(2, 2);
  missing.addChannel(aochannels::kDepth);
  EXPECT_THAT(errorOf([&] { (void)aoEffectInputs(missing, camera); }), HasSubstr("normal.X"));
}

}  // namespace
}  // namespace fxt::ao_settings_test
