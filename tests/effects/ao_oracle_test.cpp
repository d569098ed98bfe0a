// The AO passes on lavapipe against numbers computed here from the published formulas, not from
// the C++ twin: the bilateral blur's Gaussian weight table and both blur axes on a real
// G-buffer, the rotation cell each pixel's spiral turns by, SAO's rotated-grid pyramid texel and
// the falloffs' normalizations. A change to a host table or a shared constant, or the same change
// in shader and twin, fails here, where the parity tests cannot see it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "ao_test_support.h"
#include "effects/ao/ao_effect.h"
#include "effects/ao/ao_kernel.h"

namespace fxt::ao_oracle_test {
namespace {

using testing::lavapipe;

constexpr float kSky = 1.0e30f;  // camera-space z of sky texels (docs/effects-ao.md, "Input policy")

AoEffectRun runOn(const AoEffectSettings& s, const AoEffectInputs& in) {
  const AoEffect effect(lavapipe(), testing::builtinShaders(), s);
  return effect.run(in, {.keepIntermediates = true});
}

// docs/effects-ao.md, "Bilateral blur": g(r) a Gaussian of sigma (R + 1) / 2, g(0) = 1.
double gaussian(int r, int blurRadius) {
  const double sigma = (blurRadius + 1) / 2.0;
  return std::exp(-(r * r) / (2.0 * sigma * sigma));
}

TEST(AoOracle, BlurWeightTableIsTheGaussianOfTheDocs) {
  for (int radius : {1, 2, 4, 7, 16}) {
    AoEffectSettings s = kAoCurrentGen;
    s.blurRadius = radius;
    const AoKernel k = aoKernel(s);
    ASSERT_EQ(k.blurWeights.size(), static_cast<std::size_t>(radius + 1));
    for (int r = 0; r <= radius; ++r) EXPECT_NEAR(k.blurWeights[r], gaussian(r, radius), 1e-15) << radius << " " << r;
  }
  // Hand values: R = 4, sigma 2.5: g(1) = exp(-0.08), g(4) = exp(-1.28) = 0.27803730...
  AoEffectSettings s = kAoCurrentGen;
  s.blurRadius = 4;
  EXPECT_NEAR(aoKernel(s).blurWeights[4], 0.2780373004531941, 1e-12);
  EXPECT_NEAR(aoKernel(s).blurWeights[1], 0.9231163463866358, 1e-12);
}

// One axis of the blur, in double: w = g(|r|) max(0, 1 - S |z_t - z_c| / z_c), the center at
// weight g(0), taps off the image or on sky skipped, sky passes through.
TexelGrid<glm::vec2> blurAxis(const TexelGrid<glm::vec2>& in, int axis, int radius, double sensitivity) {
  TexelGrid<glm::vec2> out(in.width, in.height);
  for (int y = 0; y < in.height; ++y) {
    for (int x = 0; x < in.width; ++x) {
      const glm::vec2 c = in.at(x, y);
      if (c.y >= kSky) {
        out.at(x, y) = c;
        continue;
      }
      double sum = c.x * gaussian(0, radius), weight = gaussian(0, radius);
      for (int r = -radius; r <= radius; ++r) {
        const int tx = axis == 0 ? x + r : x, ty = axis == 0 ? y : y + r;
        if (r == 0 || tx < 0 || ty < 0 || tx >= in.width || ty >= in.height) continue;
        const glm::vec2 t = in.at(tx, ty);
        if (t.y >= kSky) continue;
        const double w = gaussian(std::abs(r), radius) *
                         std::max(0.0, 1.0 - sensitivity * std::abs(double(t.y) - c.y) / c.y);
        sum += t.x * w;
        weight += w;
      }
      out.at(x, y) = glm::vec2(float(sum / weight), c.y);
    }
  }
  return out;
}

TEST(AoOracle, BothBlurAxesAreTheDocsFormulaOnARealGBuffer) {
  const AoEffectInputs in = testing::sceneAoInputs("cornell-box", 40, 24);
  for (int radius : {2, 4, 7}) {
    for (double sensitivity : {25.0, 2.0}) {
      SCOPED_TRACE(fmt::format("blur radius {} sensitivity {}", radius, sensitivity));
      AoEffectSettings s = kAoCurrentGen;
      s.blurRadius = radius;
      s.blurDepthSensitivity = sensitivity;
      const AoEffectRun run = runOn(s, in);
      const AoIntermediates& m = *run.intermediates;
      const TexelGrid<glm::vec2> x = blurAxis(m.gathered, 0, radius, sensitivity);
      const TexelGrid<glm::vec2> xy = blurAxis(m.blurredX, 1, radius, sensitivity);
      double worst = 0.0, moved = 0.0;
      for (std::size_t i = 0; i < x.texels.size(); ++i) {
        worst = std::max({worst, std::abs(double(x.texels[i].x) - m.blurredX.texels[i].x),
                          std::abs(double(xy.texels[i].x) - m.blurred.texels[i].x)});
        moved = std::max(moved, std::abs(double(m.blurredX.texels[i].x) - m.gathered.texels[i].x));
      }
      EXPECT_LT(worst, 2e-6);
      EXPECT_GT(moved, 0.01) << "the blur must have something to do";
    }
  }
}

// The camera-space point a pixel center sees at depth z (docs/effects-ao.md, the G-buffer's
// pinhole: x right, y up, looking down -z).
glm::dvec3 pointAt(int px, int py, double z, int w, int h, double projScale) {
  return {(px + 0.5 - 0.5 * w) / projScale * z, (0.5 * h - (py + 0.5)) / projScale * z, -z};
}

TEST(AoOracle, EachPixelTurnsItsSpiralByItsRotationCell) {
  // One tap on a depth ramp (nearer to the right and down, normals facing the camera), so that
  // each direction the tap can take sees its own obscurance: V tells which way the pixel's
  // spiral was turned. The cell of pixel (x, y) is 4 (y mod 4) + (x mod 4) (the 4 x 4 tile read
  // row by row, docs/effects-ao.md "Rotation"; ao_kernel.h "per tile cell 4 y + x").
  const int w = 16, h = 16;
  AoCamera camera;
  camera.fovYDegrees = 90.0;
  const double projScale = camera.projScale(h);
  ASSERT_NEAR(projScale, 8.0, 1e-12);
  testing::AoField field;
  field.depth = [](int x, int y) { return 2.0f - 0.02f * float(x) - 0.03f * float(y); };
  const AoEffectInputs in = testing::syntheticAoInputs(w, h, field, camera);
  AoEffectSettings s = kAoCurrentGen;
  s.taps = 1;
  s.mirroredTaps = false;
  s.spiralTurns = 1.0;
  s.randomRotation = true;
  s.radius = 1.5;
  s.bias = 0.0;
  s.intensity = 1.0;
  s.pixelClamp.reset();
  s.falloff = AoFalloff::Seed;
  s.mipLevels = 1;
  s.blurRadius = 0;
  const AoEffectRun run = runOn(s, in);
  const AoKernel kernel = aoKernel(s);
  // The rotations are strata of the whole circle: angle (k + 1/2) 2 pi / 16 for a permutation k.
  std::set<int> strata;
  for (const auto& r : kernel.rotations) {
    double a = std::atan2(r.y, r.x);
    if (a < 0) a += 2.0 * std::numbers::pi;
    const double k = a / (2.0 * std::numbers::pi / 16.0) - 0.5;
    EXPECT_NEAR(k, std::round(k), 1e-9);
    strata.insert(static_cast<int>(std::round(k)));
  }
  EXPECT_EQ(strata.size(), 16u);

  int compared = 0, occluded = 0;
  std::set<float> values;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double zC = in.depth.at(x, y);
      const glm::dvec3 c = pointAt(x, y, zC, w, h, projScale);
      const glm::dvec2 rot = kernel.rotations[static_cast<std::size_t>(4 * (y % 4) + (x % 4))];
      // One spiral position: alpha = 1/2, angle 2 pi T alpha = pi for T = 1.
      const double alpha = 0.5, angle = 2.0 * std::numbers::pi * 1.0 * alpha;
      const glm::dvec2 dir(std::cos(angle) * rot.x - std::sin(angle) * rot.y,
                           std::cos(angle) * rot.y + std::sin(angle) * rot.x);
      const double ssR = alpha * projScale * s.radius / zC;
      const glm::dvec2 at = dir * ssR + 0.5;
      // Skip the rare texel choice that float rounding could tip.
      if (std::abs(at.x - std::round(at.x)) < 1e-4 || std::abs(at.y - std::round(at.y)) < 1e-4) continue;
      const int qx = std::clamp(x + int(std::floor(at.x)), 0, w - 1);
      const int qy = std::clamp(y + int(std::floor(at.y)), 0, h - 1);
      const glm::dvec3 v = pointAt(qx, qy, in.depth.at(qx, qy), w, h, projScale) - c;
      const double len = glm::length(v);
      double f = 0.0;
      if (len > 0.0 && len < s.radius) f = (1.0 - len / s.radius) * std::max(v.z / len, 0.0);  // n = (0, 0, 1)
      const double want = std::clamp(1.0 - f, 0.0, 1.0);  // aoScale = intensity * 1 / taps = 1
      EXPECT_NEAR(run.visibility.at(x, y), want, 2e-6) << "pixel " << x << ", " << y;
      ++compared;
      occluded += want < 1.0;
      values.insert(run.visibility.at(x, y));
    }
  }
  EXPECT_GT(compared, 200);
  EXPECT_GT(occluded, 50);
  EXPECT_GT(values.size(), 12u) << "the rotations must show as different V";
}

TEST(AoOracle, EachPyramidTexelIsSaosRotatedGridPick) {
  // SAO (McGuire et al., HPG 2012, sec. 2.2): z_{m+1}(p) = z_m(2 p + ((p.y & 1) ^ 1, (p.x & 1) ^ 1)),
  // clamped into odd-sized levels. Every depth is distinct, so each texel names its source.
  for (const auto size : {glm::ivec2(37, 23), glm::ivec2(32, 16), glm::ivec2(5, 9)}) {
    const int w = size.x, h = size.y;
    SCOPED_TRACE(fmt::format("{}x{}", w, h));
    testing::AoField field;
    field.depth = [w](int x, int y) { return 1.0f + 0.001f * float(x + (w + 3) * y); };
    const AoEffectInputs in = testing::syntheticAoInputs(w, h, field);
    AoEffectSettings s = kAoDx11;
    s.mipLevels = 6;
    const AoEffectRun run = runOn(s, in);
    const DepthMipAtlas& atlas = run.params.atlas;
    ASSERT_GE(atlas.levels.size(), 3u);
    // Level m's texel p as a full-resolution pixel, by the formula applied m times.
    std::vector<glm::ivec2> sizes{{w, h}};
    for (std::size_t m = 1; m < atlas.levels.size(); ++m) {
      sizes.emplace_back(std::max(1, w >> m), std::max(1, h >> m));
      EXPECT_EQ(atlas.levels[m].width, sizes[m].x);
      EXPECT_EQ(atlas.levels[m].height, sizes[m].y);
    }
    for (std::size_t m = 0; m < atlas.levels.size(); ++m) {
      for (int y = 0; y < sizes[m].y; ++y) {
        for (int x = 0; x < sizes[m].x; ++x) {
          glm::ivec2 p(x, y);
          for (std::size_t k = m; k > 0; --k) {
            p = glm::min(2 * p + glm::ivec2((p.y & 1) ^ 1, (p.x & 1) ^ 1), sizes[k - 1] - 1);
          }
          const float got = run.intermediates->atlas.at(atlas.levels[m].x + x, atlas.levels[m].y + y);
          ASSERT_EQ(got, in.depth.at(p.x, p.y)) << "level " << m << " texel " << x << ", " << y;
        }
      }
    }
  }
}

TEST(AoOracle, FalloffNormalizationsAreThePapers) {
  // V = 1 - intensity * k * sum / taps with k = 1 (the seed), 2 (Alchemy's 2 sigma / s, sigma =
  // 1, s = taps) and 5 (SAO's 5 sigma / N): docs/effects-ao.md, "Falloffs". One tap on a 9 x 9
  // plane at depth 2 with a bump at depth 1.8 where the tap lands (pixel (1, 4) from (4, 4)).
  AoCamera camera;
  camera.fovYDegrees = 90.0;
  const double radius = 2.4;
  testing::AoField field;
  field.depth = [](int x, int y) { return y == 4 && x == 1 ? 1.8f : 2.0f; };
  const AoEffectInputs in = testing::syntheticAoInputs(9, 9, field, camera);
  const glm::dvec3 c = pointAt(4, 4, 2.0, 9, 9, 4.5), q = pointAt(1, 4, 1.8, 9, 9, 4.5);
  const glm::dvec3 v = q - c;
  const double vv = glm::dot(v, v), len = std::sqrt(vv), vn = v.z, r2 = radius * radius;
  const struct {
    AoFalloff falloff;
    double k, f;
  } cases[] = {
      {AoFalloff::Seed, 1.0, (1.0 - len / radius) * (vn / len)},
      {AoFalloff::Alchemy, 2.0, (vn / radius) / (vv / r2 + 0.01)},
      {AoFalloff::Sao, 5.0, std::pow(1.0 - vv / r2, 3.0) * (vn / radius) / (vv / r2 + 0.01)},
  };
  for (const auto& k : cases) {
    AoEffectSettings s = kAoDx11;
    s.taps = 1;
    s.mirroredTaps = false;
    s.spiralTurns = 1.0;
    s.randomRotation = false;
    s.radius = radius;
    s.bias = 0.0;
    s.intensity = 0.25;  // keeps V inside (0, 1), where the clamp cannot hide k
    s.falloff = k.falloff;
    s.blurRadius = 0;
    s.mipLevels = 1;
    const AoEffectRun run = runOn(s, in);
    const double want = 1.0 - 0.25 * k.k * k.f;
    ASSERT_GT(want, 0.0);
    EXPECT_NEAR(run.visibility.at(4, 4), want, 2e-6) << static_cast<int>(k.falloff);
  }
}

}  // namespace
}  // namespace fxt::ao_oracle_test
