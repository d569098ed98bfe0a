// The motion-blur knobs: the tiers are the seed's table, every knob is checked with a message
// naming it, and lengths resolve to pixels (resolution independence) with the seed's tile rule.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "effects/motionblur/motion_blur_params.h"

namespace fxt::motion_blur_settings_test {
namespace {

using ::testing::HasSubstr;

std::string settingsError(const MotionBlurSettings& s, int width = 640, int height = 360) {
  try {
    (void)resolveMotionBlur(s, width, height);
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted: " << describe(s);
  return {};
}

TEST(MotionBlurSettings, TiersAreTheSeedsTable) {
  const MotionBlurSettings& current = motionBlurTier("current-gen");
  EXPECT_EQ(current.taps, 7);  // 6 samples + center
  EXPECT_EQ(current.jitter, JitterPattern::Checkerboard);
  EXPECT_EQ(current.maxRadius.value, 10.0);
  EXPECT_EQ(current.maxRadius.unit, ScreenUnit::Pixels);
  const MotionBlurSettings& dx11 = motionBlurTier("dx11");
  EXPECT_EQ(dx11.taps, 9);
  EXPECT_EQ(dx11.jitter, JitterPattern::Random4x4);
  EXPECT_EQ(dx11.maxRadius.value, 18.0);
  for (const auto* tier : {&current, &dx11}) {
    EXPECT_TRUE(tier->branchOnVelocity) << tier->name;     // "branch on velocity"
    EXPECT_TRUE(tier->alternateVelocities) << tier->name;  // "alternate samples between Vc and Vn"
    EXPECT_FALSE(tier->tileSize) << tier->name;            // N = max radius
    // Tile N x N with N the max blur, both tiers.
    EXPECT_EQ(resolveMotionBlur(*tier, 1280, 720).constants.tileSize, int(tier->maxRadius.value));
  }
  EXPECT_THAT(motionBlurTierNames(), ::testing::ElementsAre("current-gen", "dx11"));
  try {
    (void)motionBlurTier("ps5");
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("current-gen, dx11"));
  }
}

TEST(MotionBlurSettings, EveryKnobIsCheckedByName) {
  MotionBlurSettings s = kMotionBlurCurrentGen;
  s.taps = 8;
  EXPECT_THAT(settingsError(s), HasSubstr("taps: 8 must be odd"));
  s = kMotionBlurCurrentGen;
  s.taps = 65;
  EXPECT_THAT(settingsError(s), HasSubstr("taps: 65"));
  s = kMotionBlurCurrentGen;
  s.maxRadius.value = -1.0;
  EXPECT_THAT(settingsError(s), HasSubstr("max_radius: -1"));
  s.maxRadius.value = std::nan("");
  EXPECT_THAT(settingsError(s), HasSubstr("max_radius: nan must be in"));
  s = kMotionBlurCurrentGen;
  s.maxRadius.value = 600.0;
  EXPECT_THAT(settingsError(s), HasSubstr("max_radius: 600 px is 600 px at 640x360"));
  s = kMotionBlurCurrentGen;
  s.tileSize = ScreenLength{0.0};
  EXPECT_THAT(settingsError(s), HasSubstr("tile_size: 0"));
  s = kMotionBlurCurrentGen;
  s.softDepthExtent = 0.0;
  EXPECT_THAT(settingsError(s), HasSubstr("soft_depth_extent: 0"));
  s = kMotionBlurCurrentGen;
  s.centerWeight = -2.0;
  EXPECT_THAT(settingsError(s), HasSubstr("center_weight: -2"));
  EXPECT_THAT(settingsError(kMotionBlurCurrentGen, 0, 10), HasSubstr("image size 0x10"));
}

TEST(MotionBlurSettings, RadiiInScreenUnitsScaleWithTheImage) {
  MotionBlurSettings s = kMotionBlurCurrentGen;
  s.maxRadius = {10.0 / 720.0, ScreenUnit::ImageHeight};
  EXPECT_FLOAT_EQ(resolveMotionBlur(s, 1280, 720).constants.maxRadius, 10.0f);
  EXPECT_FLOAT_EQ(resolveMotionBlur(s, 1920, 1080).constants.maxRadius, 15.0f);
  EXPECT_EQ(resolveMotionBlur(s, 1920, 1080).constants.tileSize, 15);
  // A radius between whole pixels gets the next whole tile, so no velocity outreaches a tile.
  EXPECT_EQ(resolveMotionBlur(s, 1000, 500).constants.tileSize, 7);  // 6.94 px
  EXPECT_THAT(settingsError(s, 64, 36), HasSubstr("is 0.5 px at 64x36"));
}

TEST(MotionBlurSettings, TilesCoverImagesThatAreNotMultiples) {
  const auto c = resolveMotionBlur(kMotionBlurDx11, 1280, 720).constants;
  EXPECT_EQ(c.tileSize, 18);
  EXPECT_EQ(c.tilesX, 72);  // 1280 / 18 = 71.1: the last column of tiles is partial
  EXPECT_EQ(c.tilesY, 40);  // 720 / 18 = 40 exactly
  MotionBlurSettings s = kMotionBlurCurrentGen;
  s.tileSize = ScreenLength{4.0};
  const auto small = resolveMotionBlur(s, 9, 5).constants;
  EXPECT_EQ(small.tilesX, 3);
  EXPECT_EQ(small.tilesY, 2);
}

TEST(MotionBlurSettings, NamesRoundTrip) {
  for (auto j : {JitterPattern::None, JitterPattern::Checkerboard, JitterPattern::Random4x4}) {
    EXPECT_EQ(parseJitter(jitterName(j)), j);
  }
  for (auto e : {VelocityEncoding::Float, VelocityEncoding::Unorm16, VelocityEncoding::Unorm8}) {
    EXPECT_EQ(parseEncoding(encodingName(e)), e);
  }
  EXPECT_EQ(parseUnit("height"), ScreenUnit::ImageHeight);
  try {
    (void)parseJitter("blue-noise");
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("none, checkerboard, random-4x4"));
  }
}

}  // namespace
}  // namespace fxt::motion_blur_settings_test
