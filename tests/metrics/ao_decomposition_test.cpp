// The AO error decomposition: orientation of each part, and the parts adding up exactly.
#include "metrics/ao_decomposition.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "synthetic.h"

namespace fxt::metrics::ao_decomposition_test {
namespace {

using fxt::testing::planeImage;
using fxt::testing::Rng;

constexpr int kW = 48, kH = 32;

struct Three {
  Image truth, heightField, shader;
};

// The height field misses the occluders in the left third (it sees 0.125 more light there);
// the shader adds its own noise on top of the height field.
Three makeThree(double shaderNoise) {
  Rng rng(1);
  Three t{planeImage(kW, kH, "ao.V", [&](int, int) { return 0.25 + 0.5 * rng.uniform(); }), {}, {}};
  t.heightField = t.truth;
  auto h = t.heightField.channel("ao.V");
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW / 3; ++x) h[t.heightField.index(x, y)] += 0.125f;
  t.shader = t.heightField;
  for (float& v : t.shader.channel("ao.V")) v = static_cast<float>(v + shaderNoise * rng.normal());
  return t;
}

AoDecomposition decompose(const Three& t, const Mask& m) {
  return decomposeAoError(channelSet(t.truth, {"ao.V"}), channelSet(t.heightField, {"ao.V"}),
                          channelSet(t.shader, {"ao.V"}), m);
}

TEST(AoDecomposition, ScreenLimitShaderErrorAndTotalAddUp) {
  const Three t = makeThree(0.03);
  const AoDecomposition d = decompose(t, Mask("all", kW, kH, true));
  // Screen limit: reference truth, candidate height field: +0.125 on a third of the pixels.
  EXPECT_NEAR(d.screenLimit.bias, 0.125 / 3.0, 1e-6);
  EXPECT_NEAR(d.screenLimit.maxAbs, 0.125, 1e-6);
  EXPECT_NEAR(d.shaderError.rmse, 0.03, 0.003);
  EXPECT_NEAR(d.total.mse, d.screenLimit.mse + d.shaderError.mse + 2.0 * d.crossTerm, 1e-12);
  EXPECT_EQ(d.total.samples, std::size_t(kW) * kH);
}

TEST(AoDecomposition, AShaderThatMatchesTheHeightFieldOnlyLacksTheScreen) {
  const Three t = makeThree(0.0);
  const AoDecomposition d = decompose(t, Mask("all", kW, kH, true));
  EXPECT_EQ(d.shaderError.mse, 0.0);
  EXPECT_EQ(d.crossTerm, 0.0);
  EXPECT_EQ(d.total.mse, d.screenLimit.mse);
}

TEST(AoDecomposition, CompensatingShaderHasANegativeCrossTerm) {
  // A shader that darkens exactly where the height field is too bright recovers the truth.
  Three t = makeThree(0.0);
  t.shader = t.truth;
  const AoDecomposition d = decompose(t, Mask("all", kW, kH, true));
  EXPECT_EQ(d.total.mse, 0.0);
  EXPECT_LT(d.crossTerm, 0.0);
  EXPECT_NEAR(d.screenLimit.mse + d.shaderError.mse + 2.0 * d.crossTerm, 0.0, 1e-12);
}

TEST(AoDecomposition, RejectsMismatchedImagesAndNaNInsideTheMask) {
  Three t = makeThree(0.01);
  t.heightField.channel("ao.V")[3] = std::nanf("");
  EXPECT_THROW((void)decompose(t, Mask("all", kW, kH, true)), Error);
  const Image small = planeImage(kW / 2, kH, "ao.V", [](int, int) { return 0.5; });
  EXPECT_THROW((void)decomposeAoError(channelSet(t.truth, {"ao.V"}), channelSet(small, {"ao.V"}),
                                      channelSet(t.shader, {"ao.V"}), Mask("all", kW, kH, true)),
               Error);
}

}  // namespace
}  // namespace fxt::metrics::ao_decomposition_test
