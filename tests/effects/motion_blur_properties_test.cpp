// Properties of the motion blur on lavapipe that hold whatever the scene: still images stay
// sharp, uniform images stay uniform, the output is finite for every velocity and for
// non-finite input (the policy of docs/effects-motion-blur.md), TileMax and NeighborMax are the
// brute-force maxima, a moving edge blurs over the right span, and runs repeat bit for bit.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "effects/motionblur/motion_blur_effect.h"
#include "effects/motionblur/motion_blur_math.h"
#include "effects/motionblur/motion_blur_twin.h"
#include "effects_test_support.h"

namespace fxt::motion_blur_properties_test {
namespace {

using testing::lavapipe;
using testing::sameBits;
using testing::SyntheticField;
using testing::syntheticInputs;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

MotionBlurRun runOn(const MotionBlurSettings& settings, const MotionBlurInputs& in) {
  const MotionBlurEffect effect(lavapipe(), testing::builtinShaders(), settings);
  return effect.run(in, {.keepIntermediates = true});
}

MotionBlurSettings withEncoding(MotionBlurSettings s, VelocityEncoding e) {
  s.velocityEncoding = e;
  return s;
}

// A deterministic "random" velocity per pixel, up to `scale` px per component.
glm::vec2 hashVelocity(int x, int y, float scale) {
  std::uint32_t h =
      static_cast<std::uint32_t>(x) * 73856093u ^ static_cast<std::uint32_t>(y) * 19349663u;
  h = (h ^ (h >> 13)) * 0x5bd1e995u;
  const float a = static_cast<float>(h & 0xffffu) / 65535.0f * 2.0f - 1.0f;
  const float b = static_cast<float>(h >> 16) / 65535.0f * 2.0f - 1.0f;
  return {a * scale, b * scale};
}

TEST(MotionBlurProperties, ZeroVelocityReturnsTheInputExactly) {
  // A real G-buffer's colors and depths (sky included), with all motion removed.
  MotionBlurInputs in = testing::sceneInputs("hard-cases", 97, 53);
  for (auto& v : in.velocity.texels) v = glm::vec2(0.0f);
  for (const auto* tier : {&kMotionBlurCurrentGen, &kMotionBlurDx11}) {
    for (auto encoding :
         {VelocityEncoding::Float, VelocityEncoding::Unorm16, VelocityEncoding::Unorm8}) {
      SCOPED_TRACE(fmt::format("{} {}", tier->name, encodingName(encoding)));
      const MotionBlurRun run = runOn(withEncoding(*tier, encoding), in);
      for (std::size_t i = 0; i < in.color.texels.size(); ++i) {
        for (int k = 0; k < 3; ++k) {
          ASSERT_TRUE(sameBits(run.output.texels[i][k], in.color.texels[i][k])) << "pixel " << i;
        }
      }
    }
  }
}

TEST(MotionBlurProperties, UniformColorStaysUniformWhateverTheVelocity) {
  const glm::vec3 gray(0.3f, 0.6f, 0.9f);
  SyntheticField field;
  field.color = [&](int, int) { return gray; };
  // Velocities up to twice the max radius, depths in steps, so every weight case occurs.
  field.velocity = [](int x, int y) { return hashVelocity(x, y, 36.0f); };
  field.depth = [](int x, int y) { return 1.0f + static_cast<float>((x / 7 + y / 5) % 4); };
  const MotionBlurInputs in = syntheticInputs(83, 61, field);
  for (const auto* tier : {&kMotionBlurCurrentGen, &kMotionBlurDx11}) {
    MotionBlurSettings s = *tier;
    s.branchOnVelocity = false;  // every pixel gathers
    const MotionBlurRun run = runOn(s, in);
    for (const auto& c : run.output.texels) {
      for (int k = 0; k < 3; ++k) {
        // sum / weight of equal colors: the two sums round differently, by <= ~2 * 9 * 2^-24.
        ASSERT_NEAR(c[k], gray[k], gray[k] * 0x1p-19) << tier->name;
      }
    }
  }
}

TEST(MotionBlurProperties, OutputIsFiniteForEveryVelocity) {
  const float r = 10.0f;  // current gen's max radius
  const float speeds[] = {0.0f, 1e-8f, r, r * (1.0f + 1e-6f), 1e3f * r, 3.0e38f};
  for (const float speed : speeds) {
    SCOPED_TRACE(fmt::format("|v| = {:g} px", speed));
    SyntheticField field;
    field.color = [](int x, int y) {
      return glm::vec3(static_cast<float>((x * 7 + y * 3) % 11) / 10.0f);
    };
    // Moving in every direction, with a static and a sky half.
    field.velocity = [&](int x, int y) {
      const float a = static_cast<float>(x * 13 + y * 7);
      return x < 32 ? glm::vec2(std::cos(a), std::sin(a)) * speed : glm::vec2(0.0f);
    };
    field.depth = [](int x, int) { return x % 16 < 8 ? 2.0f : kInf; };
    const MotionBlurInputs in = syntheticInputs(48, 30, field);
    const MotionBlurRun run = runOn(kMotionBlurCurrentGen, in);
    for (const auto& c : run.output.texels)
      ASSERT_TRUE(std::isfinite(c.r) && std::isfinite(c.g) && std::isfinite(c.b));
    // Velocities never leave the max radius after the clamp (up to the encode's rounding).
    for (const auto& p : run.intermediates->packed.texels) {
      const glm::vec2 v = mbmath::decodeVelocity(glm::vec2(p.x, p.y), r);
      ASSERT_LE(glm::length(v), r * (1.0f + 1e-6f));
    }
  }
}

TEST(MotionBlurProperties, ExactlyTheMaxRadiusIsKept) {
  SyntheticField field;
  field.velocity = [](int, int) { return glm::vec2(10.0f, 0.0f); };
  const MotionBlurRun run = runOn(kMotionBlurCurrentGen, syntheticInputs(20, 20, field));
  for (const auto& t : run.intermediates->tileMax.texels) {
    EXPECT_EQ(t.x, 10.0f);
    EXPECT_EQ(t.y, 0.0f);
  }
}

// The non-finite policy, value by value (docs/effects-motion-blur.md, "Non-finite input").
TEST(MotionBlurProperties, NonFiniteInputFollowsThePolicy) {
  SyntheticField field;
  field.color = [](int x, int y) {
    if (x == 3 && y == 3) return glm::vec3(kNaN, kInf, -kInf);
    return glm::vec3(0.25f, 0.5f, 0.75f);
  };
  field.velocity = [](int x, int y) {
    if (x == 5 && y == 1) return glm::vec2(kNaN, kNaN);
    if (x == 6 && y == 1) return glm::vec2(kInf, 0.0f);
    if (x == 7 && y == 1) return glm::vec2(-kInf, kInf);
    if (x >= 20) return glm::vec2(6.0f, 2.0f);  // a moving half that gathers the bad pixels
    return glm::vec2(0.0f);
  };
  field.depth = [](int x, int y) {
    if (x == 1 && y == 2) return kNaN;
    if (x == 2 && y == 2) return -5.0f;
    if (x == 3 && y == 2) return -kInf;
    if (x == 22 && y == 9) return kNaN;
    return y > 15 ? kInf : 3.0f;
  };
  const MotionBlurInputs in = syntheticInputs(40, 24, field);

  const InputHealth health = inspect(in);
  EXPECT_EQ(health.nonFiniteColor, 3u);
  EXPECT_EQ(health.nonFiniteVelocity, 5u);
  EXPECT_EQ(health.badDepth, 4u);  // NaN, negative, -inf, NaN; +inf sky is not a fault

  for (const auto* tier : {&kMotionBlurCurrentGen, &kMotionBlurDx11}) {
    SCOPED_TRACE(tier->name);
    const MotionBlurRun run = runOn(*tier, in);
    const auto& packed = run.intermediates->packed;
    const float r = run.params.constants.maxRadius;
    const auto decoded = [&](int x, int y) {
      return mbmath::decodeVelocity(glm::vec2(packed.at(x, y).x, packed.at(x, y).y), r);
    };
    EXPECT_EQ(decoded(5, 1), glm::vec2(0.0f));                  // NaN: no motion
    EXPECT_EQ(decoded(6, 1), glm::vec2(r, 0.0f));               // +inf: the max radius
    EXPECT_NEAR(decoded(7, 1).x, -r / std::sqrt(2.0f), 1e-5f);  // (-inf, inf): its diagonal
    EXPECT_NEAR(decoded(7, 1).y, r / std::sqrt(2.0f), 1e-5f);
    EXPECT_EQ(packed.at(1, 2).z, shader::kMbFarDepth);  // NaN depth: far
    EXPECT_EQ(packed.at(2, 2).z, 0.0f);                 // negative: at the camera
    EXPECT_EQ(packed.at(3, 2).z, 0.0f);
    EXPECT_EQ(packed.at(0, 20).z, shader::kMbFarDepth);  // sky: far
    // A still pixel with a non-finite color shows black; every output is finite.
    EXPECT_EQ(run.output.at(3, 3), glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
    for (const auto& c : run.output.texels) {
      ASSERT_TRUE(std::isfinite(c.r) && std::isfinite(c.g) && std::isfinite(c.b));
    }
    EXPECT_EQ(run.health.nonFiniteColor, 3u);
  }
}

// Brute force: the longest velocity among the pixels of each tile, and among the pixels of
// each 3 x 3 block of tiles, straight from the packed velocities (lengths in double).
void expectBruteForceMaxima(const MotionBlurSettings& settings, int width, int height) {
  SCOPED_TRACE(fmt::format("{} at {}x{}", settings.name, width, height));
  SyntheticField field;
  field.velocity = [](int x, int y) { return hashVelocity(x, y, 14.0f); };
  const MotionBlurRun run = runOn(settings, syntheticInputs(width, height, field));
  const auto& c = run.params.constants;
  const auto& mid = *run.intermediates;
  const auto speedAt = [&](int x, int y) {
    const glm::dvec2 v =
        glm::dvec2(mbmath::decodeVelocity(glm::vec2(mid.packed.at(x, y)), c.maxRadius));
    return glm::length(v);
  };
  // The longest velocity over the pixels of tiles [tx0, tx1] x [ty0, ty1] (clipped to the
  // image), and whether `chosen` is one of those pixels' velocities.
  const auto check = [&](int tx0, int ty0, int tx1, int ty1, glm::vec2 chosen) {
    double best = 0.0;
    bool found = false;
    for (int y = std::max(ty0, 0) * c.tileSize; y < std::min((ty1 + 1) * c.tileSize, height); ++y) {
      for (int x = std::max(tx0, 0) * c.tileSize; x < std::min((tx1 + 1) * c.tileSize, width);
           ++x) {
        best = std::max(best, speedAt(x, y));
        found |= mbmath::decodeVelocity(glm::vec2(mid.packed.at(x, y)), c.maxRadius) == chosen;
      }
    }
    EXPECT_TRUE(found) << "the maximum is not one of the region's velocities";
    // The shaders rank by |v|^2 in float: velocities clamped to the max radius tie up to that
    // rounding, so any of them may win; between others the order is exact.
    const double length = glm::length(glm::dvec2(chosen));
    EXPECT_LE(length, best);
    EXPECT_GE(length, best * (1.0 - 1e-6));
  };
  ASSERT_EQ(mid.tileMax.width, (width + c.tileSize - 1) / c.tileSize);
  ASSERT_EQ(mid.tileMax.height, (height + c.tileSize - 1) / c.tileSize);
  for (int ty = 0; ty < c.tilesY; ++ty) {
    for (int tx = 0; tx < c.tilesX; ++tx) {
      SCOPED_TRACE(fmt::format("tile ({}, {})", tx, ty));
      check(tx, ty, tx, ty, mid.tileMax.at(tx, ty));
      check(tx - 1, ty - 1, std::min(tx + 1, c.tilesX - 1), std::min(ty + 1, c.tilesY - 1),
            mid.neighborMax.at(tx, ty));
    }
  }
}

TEST(MotionBlurProperties, TileAndNeighborMaxAreTheBruteForceMaxima) {
  expectBruteForceMaxima(kMotionBlurCurrentGen, 97, 53);
  expectBruteForceMaxima(kMotionBlurDx11, 97, 53);
  expectBruteForceMaxima(kMotionBlurDx11, 90, 54);  // an exact multiple of 18
  MotionBlurSettings smallTiles = kMotionBlurCurrentGen;
  smallTiles.name = "tile 3 px";
  smallTiles.tileSize = ScreenLength{3.0};
  smallTiles.velocityEncoding = VelocityEncoding::Unorm8;
  expectBruteForceMaxima(smallTiles, 40, 29);
}

// A vertical edge between two colors, the whole image moving right by v: pixels farther than
// |v| from the edge keep their color, pixels at the edge mix both, monotonically across it.
TEST(MotionBlurProperties, AMovingEdgeBlursOverItsVelocity) {
  constexpr int kEdge = 40;
  constexpr int kSpeed = 6;
  SyntheticField field;
  field.color = [](int x, int) { return glm::vec3(x < kEdge ? 0.0f : 1.0f); };
  field.velocity = [](int, int) { return glm::vec2(float(kSpeed), 0.0f); };
  const MotionBlurInputs in = syntheticInputs(80, 24, field);
  for (const auto* tier : {&kMotionBlurCurrentGen, &kMotionBlurDx11}) {
    SCOPED_TRACE(tier->name);
    MotionBlurSettings s = *tier;
    s.jitter = JitterPattern::None;  // rows alike, so one row tells
    const MotionBlurRun run = runOn(s, in);
    const int y = 12;
    for (int x = 0; x < 80; ++x) {
      const float v = run.output.at(x, y).r;
      if (x < kEdge - kSpeed - 1) {
        EXPECT_EQ(v, 0.0f) << x;
      }
      if (x > kEdge + kSpeed) {
        EXPECT_EQ(v, 1.0f) << x;
      }
      if (x > 0) {
        EXPECT_GE(v, run.output.at(x - 1, y).r) << x;
      }
    }
    EXPECT_GT(run.output.at(kEdge - 1, y).r, 0.1f);
    EXPECT_LT(run.output.at(kEdge, y).r, 0.9f);
  }
}

// A static background and a bright square moving right in front: the square's color spreads
// over the background ahead of and behind it (foreground cone), the background does not spread
// over the square's far interior, and far from the square nothing changes.
TEST(MotionBlurProperties, AForegroundBlursOverAStaticBackground) {
  SyntheticField field;
  const auto inSquare = [](int x, int y) { return x >= 30 && x < 50 && y >= 10 && y < 30; };
  field.color = [&](int x, int y) { return inSquare(x, y) ? glm::vec3(1.0f) : glm::vec3(0.0f); };
  field.velocity = [&](int x, int y) {
    return inSquare(x, y) ? glm::vec2(8.0f, 0.0f) : glm::vec2(0.0f);
  };
  field.depth = [&](int x, int y) { return inSquare(x, y) ? 1.0f : 5.0f; };
  const MotionBlurRun run = runOn(kMotionBlurDx11, syntheticInputs(80, 40, field));
  const int y = 20;
  EXPECT_GT(run.output.at(52, y).r, 0.05f) << "ahead of the square";
  EXPECT_GT(run.output.at(27, y).r, 0.05f) << "behind the square";
  EXPECT_EQ(run.output.at(70, y).r, 0.0f) << "far from the square";
  EXPECT_GT(run.output.at(40, y).r, 0.9f) << "the square's middle";
}

TEST(MotionBlurProperties, RunsRepeatBitForBit) {
  const MotionBlurInputs in = testing::sceneInputs("cornell-box", 128, 72);
  MotionBlurInputs fast = in;
  for (auto& v : fast.velocity.texels) v *= 5.0f;
  const MotionBlurEffect effect(lavapipe(), testing::builtinShaders(), kMotionBlurDx11);
  const MotionBlurRun a = effect.run(fast);
  const MotionBlurRun b = effect.run(fast);
  ASSERT_EQ(a.output.texels.size(), b.output.texels.size());
  EXPECT_EQ(0, std::memcmp(a.output.texels.data(), b.output.texels.data(),
                           a.output.texels.size() * sizeof(glm::vec4)));
  // A times-only run (the sweep's timing repeats) runs the same passes and reads nothing back.
  const MotionBlurRun timed = effect.run(fast, {.timesOnly = true});
  testing::expectSamePassesTimed(a, timed);
  EXPECT_TRUE(timed.output.texels.empty());
  // The twin does not depend on its thread count either.
  const auto oneThread = [&] {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    return MotionBlurTwin<float>(a.params).run(fast).output;
  }();
  const auto allThreads = MotionBlurTwin<float>(a.params).run(fast).output;
  EXPECT_EQ(0, std::memcmp(oneThread.texels.data(), allThreads.texels.data(),
                           oneThread.texels.size() * sizeof(glm::vec4)));
}

}  // namespace
}  // namespace fxt::motion_blur_properties_test
