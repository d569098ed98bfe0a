// Properties of the AO on lavapipe that hold whatever the scene: an open plane is unoccluded
// (exactly, within the documented bias), a single tap gives the seed's falloff computed by hand,
// a crease darkens and open floor does not, the output is finite and in [0, 1] for tiny and huge
// radii, sky, depth 0, NaN, grazing and zero normals, the pyramid never averages depths, the
// bilateral blur does not bleed across a depth step, sky has its policy, and runs repeat.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "ao_test_support.h"
#include "effects/ao/ao_effect.h"
#include "effects/ao/ao_twin.h"
#include "effects/vulkan/command_recorder.h"
#include "effects/vulkan/gpu_buffer.h"

namespace fxt::ao_properties_test {
namespace {

using testing::AoField;
using testing::lavapipe;
using testing::planeField;
using testing::syntheticAoInputs;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

AoEffectRun runOn(const AoEffectSettings& settings, const AoEffectInputs& in, bool keep = false) {
  const AoEffect effect(lavapipe(), testing::builtinShaders(), settings);
  return effect.run(in, {.keepIntermediates = keep});
}

AoEffectSettings with(AoEffectSettings s, void (*edit)(AoEffectSettings&)) {
  edit(s);
  s.name = "custom";
  return s;
}

std::uint32_t hash(int x, int y) {
  std::uint32_t h = static_cast<std::uint32_t>(x) * 73856093u ^ static_cast<std::uint32_t>(y) * 19349663u;
  h = (h ^ (h >> 13)) * 0x5bd1e995u;
  return h ^ (h >> 15);
}

float unit(std::uint32_t h) { return static_cast<float>(h & 0xffffu) / 65535.0f; }

// --- Open planes -------------------------------------------------------------------------------

TEST(AoProperties, PlaneFacingTheCameraIsExactlyUnoccluded) {
  // Every tap lands on the plane, so v = Q - C lies in it (v.z is exactly 0) and v.n = 0 for
  // every falloff, format and normal source: V = 1 with no tolerance, bias or not.
  const AoEffectInputs in = syntheticAoInputs(61, 47, AoField{});
  std::vector<AoEffectSettings> settings;
  for (const auto* tier : {&kAoCurrentGen, &kAoDx11}) {
    for (auto falloff : {AoFalloff::Seed, AoFalloff::Alchemy, AoFalloff::Sao}) {
      AoEffectSettings s = *tier;
      s.falloff = falloff;
      s.bias = 0.0;
      settings.push_back(s);
    }
    settings.push_back(with(*tier, [](AoEffectSettings& s) { s.normalSource = NormalSource::Depth; }));
    settings.push_back(with(*tier, [](AoEffectSettings& s) {
      s.depthFormat = DepthFormat::D24;
      s.normalEncoding = NormalEncoding::Oct8;
    }));
  }
  for (const auto& s : settings) {
    SCOPED_TRACE(describe(s));
    const AoEffectRun run = runOn(s, in);
    for (float v : run.visibility.texels) ASSERT_EQ(v, 1.0f);
    for (float m : run.mask.texels) ASSERT_EQ(m, 1.0f);
  }
}

TEST(AoProperties, TiltedOpenPlaneIsUnoccludedWithinTheBias) {
  // A plane at 45 degrees to the view axis, depths 2.6 to 9.2 m. In exact arithmetic every tap
  // is in the plane (v.n = 0); what remains is rounding (float reconstruction, D24 steps, the
  // octahedral normal's ~1 degree), and the default bias (seed: 0.05 in cos, ~3 degrees) is
  // there to absorb it: V = 1 exactly.
  const AoCamera camera;
  const AoField plane = planeField({0.0, 0.0, -4.0}, glm::normalize(glm::dvec3(0.0, 1.0, 1.0)), camera, 61, 47);
  const AoEffectInputs in = syntheticAoInputs(61, 47, plane, camera);
  for (const auto* tier : {&kAoCurrentGen, &kAoDx11}) {
    for (auto format : {DepthFormat::Linear, DepthFormat::D24, DepthFormat::D32F}) {
      for (auto source : {NormalSource::GBuffer, NormalSource::Depth}) {
        AoEffectSettings s = *tier;
        s.depthFormat = format;
        s.normalSource = source;
        s.normalEncoding = format == DepthFormat::D24 ? NormalEncoding::Oct8 : NormalEncoding::Float;
        SCOPED_TRACE(describe(s));
        const AoEffectRun run = runOn(s, in);
        for (float v : run.visibility.texels) ASSERT_EQ(v, 1.0f);
      }
    }
  }
  // Without the bias, float rounding alone is all that darkens the plane, and it is tiny.
  AoEffectSettings exact = kAoDx11;
  exact.bias = 0.0;
  exact.blurRadius = 0;
  float darkest = 1.0f;
  for (float v : runOn(exact, in).visibility.texels) darkest = std::min(darkest, v);
  EXPECT_GE(darkest, 1.0f - 1e-5f);
}

// --- Known answers -----------------------------------------------------------------------------

// One tap, by hand: a 9 x 9 image at 90 degrees fov (projScale 4.5 px), the center pixel at
// depth 2 facing the camera, r = 2.4. Turns 1 and no rotation put the single tap at angle pi,
// ssR = 0.5 * 4.5 * 2.4 / 2 = 2.7 px, i.e. 3 px to the left; a bump there at depth 1.8.
struct OneTap {
  AoCamera camera = [] {
    AoCamera c;
    c.fovYDegrees = 90.0;
    return c;
  }();
  double radius = 2.4;
  // The camera-space points, by the pinhole: x = (px + 1/2 - 4.5) / 4.5 * z.
  glm::dvec3 center{0.0, 0.0, -2.0};
  glm::dvec3 bump{(1.5 - 4.5) / 4.5 * 1.8, 0.0, -1.8};

  AoEffectSettings settings(AoFalloff falloff, bool mirrored) const {
    AoEffectSettings s = kAoDx11;
    s.taps = mirrored ? 2 : 1;
    s.mirroredTaps = mirrored;
    s.spiralTurns = 1.0;
    s.randomRotation = false;
    s.radius = radius;
    s.falloff = falloff;
    s.blurRadius = 0;
    return s;
  }
  AoEffectInputs inputs(bool mirrorBump) const {
    AoField f;
    f.depth = [=](int x, int y) { return y == 4 && (x == 1 || (mirrorBump && x == 7)) ? 1.8f : 2.0f; };
    return syntheticAoInputs(9, 9, f, camera);
  }
  // Each falloff's formula as its paper writes it, n = (0, 0, 1), z_C = 2.
  double falloff(AoFalloff which) const {
    const glm::dvec3 v = bump - center;
    const double vv = glm::dot(v, v), len = std::sqrt(vv), vn = v.z, r2 = radius * radius;
    switch (which) {
      case AoFalloff::Seed: return std::max(1.0 - len / radius, 0.0) * std::max(vn / len - 0.05, 0.0);
      case AoFalloff::Alchemy:  // u = v / r: max(u.n - beta z_C / r, 0) / (u.u + 0.01)
        return std::max(vn / radius - 0.001 * 2.0 / radius, 0.0) / (vv / r2 + 0.01);
      case AoFalloff::Sao:
        return std::pow(1.0 - vv / r2, 3.0) * std::max(vn / radius - 0.01, 0.0) / (vv / r2 + 0.01);
    }
    return 0.0;
  }
};

TEST(AoProperties, OneTapGivesEachFalloffComputedByHand) {
  const OneTap t;
  for (auto falloff : {AoFalloff::Seed, AoFalloff::Alchemy, AoFalloff::Sao}) {
    const double f = t.falloff(falloff);
    ASSERT_GT(f, 0.05) << "the bump must occlude";
    const double k = falloffNormalization(falloff);
    // One tap: V = 1 - k f. Mirrored, the same tap and its mirror at (7, 4) over 2 taps: with the
    // mirror on flat ground V = 1 - k f / 2; with a bump there too, V = 1 - k f again.
    const struct {
      bool mirrored, mirrorBump;
      double expected;
    } cases[] = {{false, false, 1.0 - k * f}, {true, false, 1.0 - k * f / 2.0}, {true, true, 1.0 - k * f}};
    for (const auto& c : cases) {
      SCOPED_TRACE(fmt::format("{} mirrored {} mirror bump {}", falloffName(falloff), c.mirrored, c.mirrorBump));
      const AoEffectRun run = runOn(t.settings(falloff, c.mirrored), t.inputs(c.mirrorBump));
      EXPECT_NEAR(run.visibility.at(4, 4), std::clamp(c.expected, 0.0, 1.0), 2e-6);
    }
  }
}

TEST(AoProperties, ACreaseDarkensAndOpenSurfacesDoNot) {
  // A floor (y = -1) meeting a wall (z = -3), the camera 1 m above the floor looking at the
  // crease. A point within r of the other plane is occluded by it; a point farther than r from
  // the other plane has only its own plane within r, and sees V = 1 exactly.
  const AoCamera camera;
  const int w = 80, h = 60;
  const double f = camera.projScale(h);
  const AoField floor = planeField({0, -1, 0}, {0, 1, 0}, camera, w, h);
  const AoField wall = planeField({0, 0, -3}, {0, 0, 1}, camera, w, h);
  AoField scene;
  scene.depth = [=](int x, int y) { return std::min(floor.depth(x, y), wall.depth(x, y)); };
  scene.normal = [=](int x, int y) { return floor.depth(x, y) < wall.depth(x, y) ? floor.normal(x, y) : wall.normal(x, y); };
  const AoEffectInputs in = syntheticAoInputs(w, h, scene, camera);
  for (const auto* tier : {&kAoCurrentGen, &kAoDx11}) {
    AoEffectSettings s = *tier;
    s.blurRadius = 0;  // the blur would carry crease values a few pixels out
    const AoEffectRun run = runOn(s, in);
    double creaseSum = 0.0;
    float creaseDarkest = 1.0f;
    int crease = 0, open = 0;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const double z = in.depth.at(x, y);
        const bool onFloor = floor.depth(x, y) < wall.depth(x, y);
        // The point's distance to the other plane: to the wall 3 - z, to the floor y + 1.
        const double height = (0.5 * h - (y + 0.5)) / f * z;
        const double toOther = onFloor ? 3.0 - z : height + 1.0;
        const float v = run.visibility.at(x, y);
        if (toOther > s.radius + 1e-3) {
          EXPECT_EQ(v, 1.0f) << tier->name << " open surface at " << x << "," << y;
          ++open;
        } else if (toOther < 0.15) {
          creaseSum += v;
          creaseDarkest = std::min(creaseDarkest, v);
          ++crease;
        }
      }
    }
    ASSERT_GT(crease, 100) << tier->name;
    ASSERT_GT(open, 2000) << tier->name;
    // The seed's falloff averaged over the taps (intensity 1) is a mild obscurance: ~0.9 on
    // average within 0.15 m of a right-angle crease (docs/effects-ao.md, "Falloffs").
    EXPECT_LT(creaseSum / crease, 0.95) << tier->name << ": the crease must darken";
    EXPECT_LT(creaseDarkest, 0.8f) << tier->name;
  }
}

// --- Hard inputs -------------------------------------------------------------------------------

// Rugged surfaces (depth 0.5..3.5 with steps) and every special value the input can hold.
AoEffectInputs hardInputs() {
  AoField f;
  f.depth = [](int x, int y) {
    switch (hash(x, y) % 23) {
      case 0: return kInf;        // sky
      case 1: return kNaN;        // read as sky
      case 2: return 0.0f;        // at the camera
      case 3: return -1.0f;       // behind the camera: read as depth 0
      case 4: return 1e-30f;      // tiny
      case 5: return 1e30f;       // past kAoMaxDepth: sky
      case 6: return 1000.0f;     // at the far plane (the default camera's)
      case 7: return 5000.0f;     // past it
      default: return 0.5f + 3.0f * unit(hash(y, x)) * ((x / 5 + y / 3) % 2 == 0 ? 1.0f : 0.3f);
    }
  };
  f.normal = [](int x, int y) {
    const std::uint32_t h = hash(x + 1000, y);
    switch (h % 11) {
      case 0: return glm::vec3(0.0f);                // zero
      case 1: return glm::vec3(kNaN, 0.0f, 1.0f);    // not a number
      case 2: return glm::vec3(kInf, 1.0f, 0.0f);    // infinite
      case 3: return glm::vec3(1.0f, 0.0f, 0.0f);    // grazing (perpendicular to the view axis)
      case 4: return glm::vec3(0.0f, 0.0f, -1.0f);   // facing away
      case 5: return glm::vec3(1e-20f, 0.0f, 0.0f);  // too short to normalize
      default:
        return glm::vec3(unit(h) * 2.0f - 1.0f, unit(h >> 16) * 2.0f - 1.0f, 0.3f + unit(h >> 8));
    }
  };
  return syntheticAoInputs(37, 29, f);
}

TEST(AoProperties, OutputIsFiniteAndInRangeForEveryHardInput) {
  const AoEffectInputs in = hardInputs();
  std::vector<AoEffectSettings> settings;
  for (const auto* tier : {&kAoCurrentGen, &kAoDx11}) {
    for (double radius : {1e-6, 0.5, 1e6}) {
      for (auto falloff : {AoFalloff::Seed, AoFalloff::Alchemy, AoFalloff::Sao}) {
        AoEffectSettings s = *tier;
        s.radius = radius;
        s.falloff = falloff;
        s.intensity = 1000.0;  // the largest: any finite sum is clamped, never NaN
        settings.push_back(s);
      }
    }
    for (auto format : {DepthFormat::D24, DepthFormat::D32F}) {
      for (bool reversed : {false, true}) {
        AoEffectSettings s = *tier;
        s.depthFormat = format;
        s.reversedZ = reversed;
        s.normalSource = reversed ? NormalSource::Depth : NormalSource::GBuffer;
        s.normalEncoding = NormalEncoding::Oct8;
        s.blurDepthSensitivity = 1e6;
        settings.push_back(s);
      }
    }
  }
  for (const auto& s : settings) {
    SCOPED_TRACE(describe(s));
    const AoEffectRun run = runOn(s, in, true);
    const AoIntermediates& mid = *run.intermediates;
    for (std::size_t i = 0; i < run.visibility.texels.size(); ++i) {
      const float v = run.visibility.texels[i];
      ASSERT_TRUE(v >= 0.0f && v <= 1.0f) << "pixel " << i << ": " << v;
      // Sky: NaN, +inf and over-far linear depth; emulated, also what is past the far plane.
      const float z = in.depth.texels[i];
      const bool emulated = s.depthFormat != DepthFormat::Linear;
      const bool sky = std::isnan(z) || z >= shader::kAoMaxDepth || (emulated && z >= 1000.0f);
      ASSERT_EQ(run.mask.texels[i], sky ? 0.0f : 1.0f) << "pixel " << i << " depth " << z;
      if (sky) {
        ASSERT_EQ(v, 1.0f) << "sky pixel " << i;
      }
    }
    for (const auto& n : mid.normals.texels) {
      ASSERT_NEAR(glm::length(glm::vec3(n)), 1.0f, 1e-6f) << "normals are unit whatever came in";
    }
    for (const MipRect& r : run.params.atlas.levels) {
      for (int y = r.y; y < r.y + r.height; ++y) {
        for (int x = r.x; x < r.x + r.width; ++x) ASSERT_TRUE(std::isfinite(mid.atlas.at(x, y)));
      }
    }
    EXPECT_GT(run.health.badDepth, 0u);
    if (s.normalSource == NormalSource::GBuffer) {
      EXPECT_GT(run.health.badNormals, 0u);
    }
    if (s.depthFormat != DepthFormat::Linear) {
      EXPECT_GT(run.health.farClipped, 0u);
    }
  }
}

TEST(AoProperties, TinyRadiusSeesNoOcclusion) {
  // r = 1e-6 at depths of 0.5 m and more projects to under 1e-4 px: every tap reads the center
  // itself (v = 0, which has no direction and adds nothing) at level 0 (findMSB(int(ssR)) =
  // findMSB(0) = -1, clamped: no log2(0)), on rugged depth with random normals.
  AoField f;
  f.depth = [](int x, int y) { return 0.5f + 3.0f * unit(hash(x, y)); };
  f.normal = [](int x, int y) {
    const std::uint32_t h = hash(y, x);
    return glm::vec3(unit(h) * 2.0f - 1.0f, unit(h >> 16) * 2.0f - 1.0f, 0.2f);
  };
  const AoEffectInputs in = syntheticAoInputs(37, 29, f);
  for (const auto* tier : {&kAoCurrentGen, &kAoDx11}) {
    AoEffectSettings s = *tier;
    s.radius = 1e-6;
    for (float v : runOn(s, in).visibility.texels) ASSERT_EQ(v, 1.0f) << tier->name;
    s.radius = 0.5;  // the same field does occlude at the tier's radius
    float darkest = 1.0f;
    for (float v : runOn(s, in).visibility.texels) darkest = std::min(darkest, v);
    EXPECT_LT(darkest, 0.9f) << tier->name;
  }
}

TEST(AoProperties, SkyOccludesNothingAndKeepsItsPolicy) {
  // A plane facing the camera on the left half, sky on the right: surface pixels by the edge have
  // taps on sky, which must not darken them; sky pixels are V = 1 with mask 0.
  AoField f;
  f.depth = [](int x, int) { return x < 20 ? 2.0f : kInf; };
  const AoEffectInputs in = syntheticAoInputs(41, 23, f);
  for (const auto* tier : {&kAoCurrentGen, &kAoDx11}) {
    const AoEffectRun run = runOn(*tier, in);
    for (int y = 0; y < 23; ++y) {
      for (int x = 0; x < 41; ++x) {
        ASSERT_EQ(run.visibility.at(x, y), 1.0f) << tier->name << " " << x << "," << y;
        ASSERT_EQ(run.mask.at(x, y), x < 20 ? 1.0f : 0.0f);
      }
    }
  }
}

TEST(AoProperties, DepthPyramidPicksDepthsAndNeverAveragesThem) {
  const AoEffectInputs in = testing::sceneAoInputs("hard-cases", 97, 53);
  const AoEffectRun run = runOn(kAoDx11, in, true);
  const auto& atlas = run.intermediates->atlas;
  const auto& levels = run.params.atlas.levels;
  ASSERT_EQ(levels.size(), 6u);
  for (std::size_t m = 1; m < levels.size(); ++m) {
    const MipRect& r = levels[m];
    for (int y = 0; y < r.height; ++y) {
      for (int x = 0; x < r.width; ++x) {
        // A level-m texel holds the depth of one full-resolution pixel of its 2^m x 2^m block
        // (clamped into the image at odd sizes).
        const float z = atlas.at(r.x + x, r.y + y);
        const int side = 1 << m;
        bool found = false;
        for (int yy = std::min(y * side, 52); yy < std::min((y + 1) * side, 53) && !found; ++yy) {
          for (int xx = std::min(x * side, 96); xx < std::min((x + 1) * side, 97) && !found; ++xx) {
            found = atlas.at(xx, yy) == z;
          }
        }
        ASSERT_TRUE(found) << "level " << m << " texel " << x << "," << y << " holds " << z;
      }
    }
  }
}

// --- The bilateral blur ------------------------------------------------------------------------

// Runs only the blur pass on the GPU, along `axis`, over a given (V, z) image.
TexelGrid<glm::vec2> gpuBlur(const AoEffectParams& p, BlurAxis axis, const TexelGrid<glm::vec2>& source) {
  const auto& context = lavapipe();
  const BilateralBlurPass pass(context, testing::builtinShaders(), p.variant);
  vk::GpuImage src(context, source.width, source.height, VK_FORMAT_R32G32_SFLOAT);
  vk::GpuImage dst(context, source.width, source.height, VK_FORMAT_R32G32_SFLOAT);
  vk::GpuBuffer tables(context, sizeof(shader::AoTables),
                       VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                       vk::BufferMemory::DeviceLocal);
  vk::CommandRecorder commands(context);
  commands.upload(src, source.bytes());
  commands.upload(tables, std::as_bytes(std::span(&p.tables, 1)));
  commands.prepareForCompute(dst);
  pass.record(commands, axis, src, tables, dst, p);
  const vk::Readback back = commands.download(dst);
  commands.submitAndWait();
  TexelGrid<glm::vec2> out(source.width, source.height);
  std::memcpy(out.texels.data(), commands.read(back).data(), out.texels.size() * sizeof(glm::vec2));
  return out;
}

TEST(AoProperties, BilateralBlurDoesNotBleedAcrossADepthStep) {
  // Near side (z = 1): V a checkerboard of 1/4 and 1/2, which the blur must average. Far side
  // (z = 1.5, 50% deeper, past 1 / sensitivity = 4%): V = 1. Powers of two keep the far side's
  // weighted mean exactly 1, so any bleeding at all shows.
  for (const BlurAxis axis : {BlurAxis::Horizontal, BlurAxis::Vertical}) {
    const bool horizontal = axis == BlurAxis::Horizontal;
    const int w = horizontal ? 24 : 7, h = horizontal ? 7 : 24;
    const AoEffectParams p = resolveAoEffect(kAoDx11, AoCamera{}, w, h);
    TexelGrid<glm::vec2> source(w, h);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const bool near = (horizontal ? x : y) < 12;
        source.at(x, y) = near ? glm::vec2((x + y) % 2 ? 0.25f : 0.5f, 1.0f) : glm::vec2(1.0f, 1.5f);
      }
    }
    const auto gpu = gpuBlur(p, axis, source);
    const auto twin = AoEffectTwin<float>(p).blurPass(source, axis);
    EXPECT_EQ(testing::compareRegion(gpu, twin, 2).texels, 0u);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const float v = gpu.at(x, y).x;
        ASSERT_EQ(gpu.at(x, y).y, source.at(x, y).y) << "depth passes through";
        if ((horizontal ? x : y) < 12) {
          // Averaged with its neighbors (strictly between the two values), and nothing of the
          // far side's 1 reaches even the pixel at the step.
          ASSERT_GT(v, 0.25f) << x << "," << y;
          ASSERT_LT(v, 0.5f) << x << "," << y;
        } else {
          ASSERT_EQ(v, 1.0f) << x << "," << y;
        }
      }
    }
  }
}

// --- Runs and results --------------------------------------------------------------------------

TEST(AoProperties, RunsRepeatBitForBitAndReportEveryPass) {
  const AoEffectInputs in = testing::sceneAoInputs("suzanne", 64, 36);
  const AoEffect effect(lavapipe(), testing::builtinShaders(), kAoDx11);
  const AoEffectRun a = effect.run(in);
  const AoEffectRun b = effect.run(in);
  ASSERT_EQ(std::memcmp(a.visibility.texels.data(), b.visibility.texels.data(),
                        a.visibility.texels.size() * sizeof(float)),
            0);
  std::vector<std::string> passes;
  for (const auto& t : a.passTimes) {
    passes.push_back(t.pass);
    EXPECT_GT(t.nanoseconds, 0.0) << t.pass;
  }
  EXPECT_EQ(passes, (std::vector<std::string>{"camera-space-z", "normals", "depth-mips", "gather",
                                              "blur-h", "blur-v"}));
  // A times-only run (the sweep's timing repeats) runs the same passes and reads nothing back.
  const AoEffectRun timed = effect.run(in, {.timesOnly = true});
  testing::expectSamePassesTimed(a, timed);
  EXPECT_TRUE(timed.visibility.texels.empty());
  EXPECT_THROW((void)effect.run(in, {.keepIntermediates = true, .timesOnly = true}), std::exception);
  const Image image = aoEffectImage(effect, a);
  EXPECT_TRUE(image.hasChannel("ao.V"));
  EXPECT_TRUE(image.hasChannel("ao.mask"));
  EXPECT_EQ(image.metadata().at("setting"), "dx11");
  EXPECT_TRUE(image.metadata().contains("time_ns.gather"));
  EXPECT_TRUE(image.metadata().contains("device"));
}

}  // namespace
}  // namespace fxt::ao_properties_test
