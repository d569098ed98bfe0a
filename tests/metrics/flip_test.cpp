// FLIP known answers that need no evaluator: identity, the c_max colours, symmetry, grey as
// RGB, linear vs sRGB input, LDR clamping, viewing distance, and bad input. Parity with
// NVIDIA's flip-evaluator is flip_parity_test.cpp.
#include "metrics/flip.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "core/image_io.h"
#include "synthetic.h"

namespace fxt::metrics::flip_test {
namespace {

using fxt::testing::Rng;
using ::testing::HasSubstr;

const std::vector<std::string> kRgb{"R", "G", "B"};

template <typename F>
Image rgbImage(int w, int h, F&& f) {
  Image image(w, h);
  for (const auto& n : kRgb) image.addChannel(n);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const dvec3 v = f(x, y);
      for (int c = 0; c < 3; ++c)
        image.channel(kRgb[std::size_t(c)])[image.index(x, y)] = float(v[c]);
    }
  }
  return image;
}

Image scene(std::uint64_t seed) {
  Rng rng(seed);
  return rgbImage(48, 32, [&](int x, int y) {
    return dvec3(0.5 + 0.4 * std::sin(0.3 * x), (x / 6 + y / 6) % 2 ? 0.8 : 0.2,
                 0.2 + 0.6 * rng.uniform());
  });
}

FlipResult run(const Image& a, const Image& b, const FlipSettings& s = {}) {
  return flip(channelSet(a, kRgb), channelSet(b, kRgb), s);
}

TEST(Flip, DefaultViewingIsAbout67PixelsPerDegree) {
  EXPECT_NEAR(pixelsPerDegree(ViewingConditions{}), 3840.0 * kPi / 180.0, 1e-12);
  EXPECT_NEAR(FlipSettings{}.pixelsPerDegree, 67.0206, 1e-4);
  EXPECT_NEAR(pixelsPerDegree({1.4, 3840, 0.7}), 2.0 * 67.0206, 1e-3);
  EXPECT_THROW((void)pixelsPerDegree({0.0, 3840, 0.7}), Error);
}

TEST(Flip, IdenticalImagesAreZeroEverywhere) {
  const Image a = scene(1);
  const FlipResult r = run(a, a);
  EXPECT_EQ(r.mean, 0.0);
  for (float v : r.map) EXPECT_EQ(v, 0.0f);
}

TEST(Flip, GreenAgainstBlueIsTheMaximumError) {
  // c_max is defined by these two colours: the colour difference maps to exactly 1 and flat
  // images have no features, so dE = 1^1.
  const Image g = rgbImage(24, 16, [](int, int) { return dvec3(0, 1, 0); });
  const Image b = rgbImage(24, 16, [](int, int) { return dvec3(0, 0, 1); });
  const FlipResult r = run(g, b);
  for (float v : r.map) EXPECT_NEAR(v, 1.0f, 1e-5f);
  for (float v : r.featureDifference)
    EXPECT_LT(v, 1e-6f);  // derivative taps sum to 0 up to rounding
}

TEST(Flip, IsSymmetricAndInTheUnitInterval) {
  const Image a = scene(2), b = scene(3);
  const FlipResult ab = run(a, b), ba = run(b, a);
  for (std::size_t i = 0; i < ab.map.size(); ++i) {
    EXPECT_EQ(ab.map[i], ba.map[i]);
    EXPECT_GE(ab.map[i], 0.0f);
    EXPECT_LE(ab.map[i], 1.0f);
  }
  EXPECT_GT(ab.mean, 0.05);
}

// A sweep scores every setting against the same truth, so the reference's stages are
// remembered: a remembered reference gives the bits a fresh one does (symmetry checks it, as
// the roles swap), and a reference that differs in one pixel is never taken for it.
TEST(Flip, ARememberedReferenceGivesTheSameBitsAsAFreshOne) {
  const Image a = scene(4), b = scene(5);
  const FlipResult ba = run(b, a);        // b's stages made
  const FlipResult ab = run(a, b);        // a's made
  const FlipResult abAgain = run(a, b);   // a's remembered
  ASSERT_EQ(ab.map.size(), ba.map.size());
  for (std::size_t i = 0; i < ab.map.size(); ++i) {
    ASSERT_EQ(ab.map[i], ba.map[i]) << i;
    ASSERT_EQ(abAgain.map[i], ab.map[i]) << i;
    ASSERT_EQ(abAgain.colorDifference[i], ab.colorDifference[i]) << i;
    ASSERT_EQ(abAgain.featureDifference[i], ab.featureDifference[i]) << i;
  }
  Image a2 = a;
  const std::size_t changed = a2.index(20, 12);
  a2.channel("G")[changed] = a.channel("G")[changed] > 0.5f ? 0.1f : 0.9f;
  const FlipResult a2b = run(a2, b), ba2 = run(b, a2);
  EXPECT_NE(a2b.map[changed], ab.map[changed]) << "the one-pixel change must be seen";
  for (std::size_t i = 0; i < a2b.map.size(); ++i) ASSERT_EQ(a2b.map[i], ba2.map[i]) << i;
  // Another viewing distance is another entry, too.
  FlipSettings far;
  far.pixelsPerDegree = 2.0 * FlipSettings{}.pixelsPerDegree;
  const FlipResult abFar = run(a, b, far), baFar = run(b, a, far);
  bool differs = false;
  for (std::size_t i = 0; i < abFar.map.size(); ++i) {
    ASSERT_EQ(abFar.map[i], baFar.map[i]) << i;
    differs = differs || abFar.map[i] != ab.map[i];
  }
  EXPECT_TRUE(differs);
}

TEST(Flip, GreyIsRgbWithEqualChannels) {
  Rng rng(4);
  Image grey(32, 24);
  auto v = grey.addChannel("ao.V");
  for (float& x : v) x = static_cast<float>(rng.uniform());
  Image grey2 = grey;
  for (float& x : grey2.channel("ao.V")) x = std::clamp(x * 0.8f + 0.05f, 0.0f, 1.0f);
  auto asRgb = [](const Image& g) {
    return rgbImage(g.width(), g.height(), [&](int x, int y) { return dvec3(g.at("ao.V", x, y)); });
  };
  const FlipResult one = flip(channelSet(grey, {"ao.V"}), channelSet(grey2, {"ao.V"}));
  const FlipResult three = run(asRgb(grey), asRgb(grey2));
  for (std::size_t i = 0; i < one.map.size(); ++i) EXPECT_EQ(one.map[i], three.map[i]);
}

TEST(Flip, LinearInputEqualsItsSrgbEncodingReadAsSrgb) {
  const Image a = scene(5), b = scene(6);
  auto encode = [](const Image& linear) {
    Image out = linear;
    for (const auto& n : kRgb)
      for (float& x : out.channel(n)) x = linearToSrgb(x);
    return out;
  };
  const FlipResult lin = run(a, b, {FlipSettings{}.pixelsPerDegree, ColorEncoding::kLinear});
  const FlipResult srgb =
      run(encode(a), encode(b), {FlipSettings{}.pixelsPerDegree, ColorEncoding::kSrgb});
  EXPECT_NEAR(lin.mean, srgb.mean, 1e-5);
}

TEST(Flip, ValuesOutsideTheLdrRangeAreClamped) {
  const Image one = rgbImage(16, 16, [](int, int) { return dvec3(1.0); });
  const Image over = rgbImage(16, 16, [](int, int) { return dvec3(1.7, 1.2, 3.0); });
  const Image zero = rgbImage(16, 16, [](int, int) { return dvec3(0.0); });
  const Image under = rgbImage(16, 16, [](int, int) { return dvec3(-0.2); });
  EXPECT_EQ(run(one, over).mean, 0.0);
  EXPECT_EQ(run(zero, under).mean, 0.0);
}

TEST(Flip, FineNoiseFadesWithViewingDistance) {
  // Farther away (more pixels per degree) the eye's filters average the noise out.
  const Image a = scene(7);
  Rng rng(8);
  Image b = a;
  for (const auto& n : kRgb)
    for (float& x : b.channel(n)) x = std::clamp(float(x + 0.1 * rng.normal()), 0.0f, 1.0f);
  const double near = run(a, b, {20.0, ColorEncoding::kLinear}).mean;
  const double standard = run(a, b).mean;
  const double far = run(a, b, {200.0, ColorEncoding::kLinear}).mean;
  EXPECT_GT(near, standard);
  EXPECT_GT(standard, far);
}

TEST(Flip, RejectsWrongChannelCountsNonFiniteValuesAndBadPpd) {
  Image a = scene(9);
  const Image b = a;
  try {
    (void)flip(channelSet(a, {"R", "G"}), channelSet(b, {"R", "G"}));
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("got 2 (R, G)"));
  }
  a.channel("G")[a.index(4, 5)] = kInfinity;
  try {
    (void)run(a, b);
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("'G'"));
    EXPECT_THAT(e.what(), HasSubstr("(4, 5)"));
  }
  EXPECT_THROW((void)run(b, b, {0.0, ColorEncoding::kLinear}), Error);
  EXPECT_THROW((void)run(b, b, {NAN, ColorEncoding::kLinear}), Error);
}

}  // namespace
}  // namespace fxt::metrics::flip_test
