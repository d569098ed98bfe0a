// Parity: every motion-blur pass on lavapipe against its float C++ twin, on G-buffers of the
// built-in scenes, at sizes that are and are not multiples of the tile size, for both tiers.
//
// Each pass is compared from the same inputs (the twin recomputes a pass from what the GPU's
// previous pass wrote), so a difference is that pass's own. Tolerances
// (docs/effects-motion-blur.md, "Parity"):
//  - velocity, TileMax, NeighborMax: the same bits. Their arithmetic is `precise` in GLSL and
//    -ffp-contract=off in C++, and uses only correctly rounded operations (+ - * / sqrt floor),
//    so both sides round identically; selection (which velocity wins a tile) is then identical.
//  - reconstruction: |gpu - twin| <= 1e-5 * max(1, |twin|). The taps read the same texels
//    (their positions are `precise`), so the difference is only lavapipe fusing the weights'
//    a * b + c into FMAs, which the twin rounds twice (<= 2^-24 relative each). The most
//    sensitive spot is the cylinder's smoothstep edge: t = (d - 0.95 s) / (0.1 s) magnifies a
//    2^-24 change of 0.95 s tenfold and its slope is <= 1.5, so a cylinder moves by <= ~1e-6 and
//    an alpha (2 cyl cyl) by <= ~2e-6. That reaches the output as dalpha |c_Y - out| / weight,
//    and a tap on that edge puts alpha ~ 1/2 into the weight: <= ~4e-6 per such tap on [0, 1]
//    colors. 1e-5 covers two in one pixel; the measured worst on these scenes is 3 ulp (~2e-7).
#include <gtest/gtest.h>

#include <algorithm>
#include <tuple>

#include "effects/motionblur/motion_blur_effect.h"
#include "effects/motionblur/motion_blur_twin.h"
#include "effects_test_support.h"

namespace fxt::motion_blur_parity_test {
namespace {

using testing::lavapipe;
using testing::sameBits;
using testing::ulpDistance;

constexpr double kReconstructionTolerance = 1e-5;

struct Size {
  int width;
  int height;
};

// 80x40: a multiple of 10 (current gen's tile); 90x54: of 18 (DX11's); 64x36 and 97x53: of
// neither, so the last row and column of tiles are partial.
constexpr Size kSizes[] = {{64, 36}, {80, 40}, {90, 54}, {97, 53}};

template <typename Texel>
std::size_t countDifferentBits(const TexelGrid<Texel>& gpu, const TexelGrid<Texel>& twin,
                               int channels, std::string* first) {
  EXPECT_EQ(gpu.width, twin.width);
  EXPECT_EQ(gpu.height, twin.height);
  std::size_t different = 0;
  for (int y = 0; y < gpu.height; ++y) {
    for (int x = 0; x < gpu.width; ++x) {
      for (int k = 0; k < channels; ++k) {
        const float g = gpu.at(x, y)[k];
        const float t = twin.at(x, y)[k];
        if (!sameBits(g, t)) {
          if (different++ == 0) *first = fmt::format("({}, {})[{}]: gpu {} twin {}", x, y, k, g, t);
        }
      }
    }
  }
  return different;
}

// Every pass of `effect` on `in` against the float twin; returns how many pixels the
// reconstruction changed visibly (by > 1e-3), and its worst ulp distance in *worstUlps.
std::size_t expectParity(const MotionBlurEffect& effect, const MotionBlurInputs& in,
                         std::int64_t* worstUlps) {
  const MotionBlurRun gpu = effect.run(in, {.keepIntermediates = true});
  const auto& mid = *gpu.intermediates;
  const MotionBlurTwin<float> twin(gpu.params);
  std::string first;
  EXPECT_EQ(countDifferentBits(mid.packed, twin.velocityPass(in.velocity, in.depth), 4, &first), 0u)
      << "velocity pass, first at " << first;
  EXPECT_EQ(countDifferentBits(mid.tileMax, twin.tileMaxPass(mid.packed), 2, &first), 0u)
      << "TileMax, first at " << first;
  EXPECT_EQ(countDifferentBits(mid.neighborMax, twin.neighborMaxPass(mid.tileMax), 2, &first), 0u)
      << "NeighborMax, first at " << first;

  const auto expected = twin.reconstructionPass(in.color, mid.packed, mid.neighborMax);
  std::size_t blurred = 0;
  *worstUlps = 0;
  for (std::size_t i = 0; i < expected.texels.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const float g = gpu.output.texels[i][k];
      const float t = expected.texels[i][k];
      EXPECT_TRUE(std::isfinite(g)) << "pixel " << i;
      *worstUlps = std::max(*worstUlps, ulpDistance(g, t));
      EXPECT_LE(std::abs(double(g) - t),
                kReconstructionTolerance * std::max(1.0, std::abs(double(t))))
          << "reconstruction at pixel " << i << " channel " << k << ": gpu " << g << " twin " << t;
    }
    const glm::vec3 change =
        glm::abs(glm::vec3(expected.texels[i]) - glm::vec3(in.color.texels[i]));
    blurred += std::max({change.x, change.y, change.z}) > 1e-3f;
  }
  return blurred;
}

// The motion the scene has at its own 640-wide resolution: longer than the max radius in
// places, so the clamp, the partial tiles and the gather are all exercised.
void atSceneScale(MotionBlurInputs& in) {
  const float scale = 640.0f / static_cast<float>(in.width());
  for (auto& v : in.velocity.texels) v *= scale;
}

class MotionBlurParity : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

TEST_P(MotionBlurParity, EveryPassMatchesItsFloatTwin) {
  const auto [tierName, scene] = GetParam();
  const MotionBlurEffect effect(lavapipe(), testing::builtinShaders(), motionBlurTier(tierName));
  std::size_t blurred = 0;
  for (const Size size : kSizes) {
    for (const bool sceneScale : {false, true}) {
      SCOPED_TRACE(fmt::format("{} {}x{}{}", scene, size.width, size.height,
                               sceneScale ? ", velocity at the scene's own resolution" : ""));
      MotionBlurInputs in = testing::sceneInputs(scene, size.width, size.height);
      if (sceneScale) atSceneScale(in);
      std::int64_t worstUlps = 0;
      blurred += expectParity(effect, in, &worstUlps);
      RecordProperty(fmt::format("worst_ulps_{}x{}_{}", size.width, size.height, sceneScale),
                     static_cast<int>(worstUlps));
    }
  }
  // The comparison means something only if the gather ran and changed pixels.
  EXPECT_GT(blurred, 100u);
}

// The tiers blur float velocities; the 16- and 8-bit encodes, the other jitters and the
// switches must match their twin too.
TEST(MotionBlurParityKnobs, EveryEncodingJitterAndSwitchMatches) {
  MotionBlurInputs in = testing::sceneInputs("suzanne", 97, 53);
  atSceneScale(in);
  std::vector<MotionBlurSettings> variants;
  for (auto encoding : {VelocityEncoding::Unorm16, VelocityEncoding::Unorm8}) {
    MotionBlurSettings s = kMotionBlurDx11;
    s.velocityEncoding = encoding;
    variants.push_back(s);
  }
  MotionBlurSettings other = kMotionBlurCurrentGen;
  other.jitter = JitterPattern::None;
  other.branchOnVelocity = false;
  other.alternateVelocities = false;
  other.taps = 15;
  other.tileSize = ScreenLength{7.0};
  other.centerWeight = 0.25;
  other.softDepthExtent = 0.02;
  variants.push_back(other);
  for (const auto& s : variants) {
    SCOPED_TRACE(describe(s));
    const MotionBlurEffect effect(lavapipe(), testing::builtinShaders(), s);
    std::int64_t worstUlps = 0;
    EXPECT_GT(expectParity(effect, in, &worstUlps), 100u);
  }
}

INSTANTIATE_TEST_SUITE_P(
    BuiltinScenes, MotionBlurParity,
    ::testing::Combine(::testing::Values(std::string("current-gen"), std::string("dx11")),
                       ::testing::Values(std::string("cornell-box"), std::string("hard-cases"),
                                         std::string("suzanne"))),
    [](const auto& param) {
      std::string name = std::get<0>(param.param) + "_" + std::get<1>(param.param);
      std::replace(name.begin(), name.end(), '-', '_');
      return name;
    });

// Float against double: the float twin stays close to the same math in double on real scenes,
// so a float problem in the algorithm (cancellation, overflow) would show here first.
TEST(MotionBlurTwinPrecision, FloatTracksDouble) {
  for (const char* tier : {"current-gen", "dx11"}) {
    const MotionBlurInputs in = testing::sceneInputs("cornell-box", 160, 90);
    const MotionBlurParams params = resolveMotionBlur(motionBlurTier(tier), 160, 90);
    const auto f = MotionBlurTwin<float>(params).run(in);
    const auto d = MotionBlurTwin<double>(params).run(in);
    double worst = 0.0;
    for (std::size_t i = 0; i < f.output.texels.size(); ++i) {
      for (int k = 0; k < 3; ++k) {
        worst = std::max(worst, std::abs(double(f.output.texels[i][k]) - d.output.texels[i][k]));
      }
    }
    // Colors are in [0, 1]; float keeps ~7 digits, and a tap that rounds to another texel in
    // double than in float would move a pixel by far more than this.
    EXPECT_LT(worst, 1e-5) << tier;
  }
}

}  // namespace
}  // namespace fxt::motion_blur_parity_test
