// Affine fit: exact recovery of a known gain/offset, identity, pure noise, a constant
// candidate, and the mask.
#include "metrics/affine_fit.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "synthetic.h"

namespace fxt::metrics::affine_fit_test {
namespace {

using fxt::testing::planeImage;
using fxt::testing::Rng;

Image randomAo(std::uint64_t seed, int w = 64, int h = 48) {
  Rng rng(seed);
  // Multiples of 1/256: a dyadic gain and offset keep g exact in float.
  return planeImage(w, h, "ao.V",
                    [&](int, int) { return std::floor(rng.uniform() * 256.0) / 256.0; });
}

AffineFit fit(const Image& ref, const Image& cand, const Mask& mask) {
  return affineFit(channelSet(ref, {"ao.V"}), channelSet(cand, {"ao.V"}), mask);
}

TEST(AffineFit, RecoversAKnownGainAndOffsetExactly) {
  // The shader is right up to its intensity: g = 0.75 s + 0.125.
  const Image shader = randomAo(1);
  Image truth = shader;
  for (float& v : truth.channel("ao.V")) v = 0.75f * v + 0.125f;
  const AffineFit f = fit(truth, shader, Mask("all", 64, 48, true));
  EXPECT_EQ(f.samples, 64u * 48u);
  EXPECT_NEAR(f.gain, 0.75, 1e-12);
  EXPECT_NEAR(f.offset, 0.125, 1e-12);
  EXPECT_GT(f.mseBefore, 1e-3);
  EXPECT_LT(f.mseAfter, 1e-24);
  EXPECT_NEAR(f.explainedShare, 1.0, 1e-12);
  EXPECT_FALSE(f.degenerate);
}

TEST(AffineFit, IdenticalImagesNeedNoFit) {
  const Image a = randomAo(2);
  const AffineFit f = fit(a, a, Mask("all", 64, 48, true));
  EXPECT_NEAR(f.gain, 1.0, 1e-12);
  EXPECT_NEAR(f.offset, 0.0, 1e-12);
  EXPECT_EQ(f.mseBefore, 0.0);
  EXPECT_EQ(f.explainedShare, 0.0);
}

TEST(AffineFit, IndependentNoiseIsNotExplained) {
  const Image truth = randomAo(3);
  Image shader = truth;
  Rng rng(4);
  for (float& v : shader.channel("ao.V")) v = static_cast<float>(v + 0.05 * rng.normal());
  const AffineFit f = fit(truth, shader, Mask("all", 64, 48, true));
  // Least squares shrinks the gain by var(g) / (var(g) + 0.05^2) ~ 0.97: a little is explained.
  EXPECT_LT(f.explainedShare, 0.05);
  EXPECT_NEAR(f.gain, 1.0, 0.06);
  EXPECT_LE(f.mseAfter, f.mseBefore);
}

TEST(AffineFit, ConstantCandidateIsDegenerate) {
  const Image truth = randomAo(5);
  const Image flat = planeImage(64, 48, "ao.V", [](int, int) { return 0.5; });
  const AffineFit f = fit(truth, flat, Mask("all", 64, 48, true));
  EXPECT_TRUE(f.degenerate);
  EXPECT_EQ(f.gain, 0.0);
  double mean = 0.0, var = 0.0;
  for (float v : truth.channel("ao.V")) mean += v;
  mean /= 64.0 * 48.0;
  for (float v : truth.channel("ao.V")) var += (v - mean) * (v - mean);
  EXPECT_NEAR(f.offset, mean, 1e-12);
  EXPECT_NEAR(f.mseAfter, var / (64.0 * 48.0), 1e-12);
}

TEST(AffineFit, FitsOnlyTheMask) {
  // Inside the mask the gain is 0.5; outside it the candidate is garbage (and NaN).
  const Image shader = randomAo(6, 8, 8);
  Image truth = shader;
  Mask top("top", 8, 8);
  for (int y = 0; y < 8; ++y) {
    for (int x = 0; x < 8; ++x) {
      float& v = truth.channel("ao.V")[truth.index(x, y)];
      if (y < 4)
        v *= 0.5f, top.set(x, y, true);
      else
        v = std::nanf("");
    }
  }
  const AffineFit f = fit(truth, shader, top);
  EXPECT_NEAR(f.gain, 0.5, 1e-12);
  EXPECT_NEAR(f.offset, 0.0, 1e-12);
  EXPECT_THROW((void)fit(truth, shader, Mask("all", 8, 8, true)), Error);
  EXPECT_THROW((void)fit(truth, shader, Mask("none", 8, 8, false)), Error);
}

}  // namespace
}  // namespace fxt::metrics::affine_fit_test
