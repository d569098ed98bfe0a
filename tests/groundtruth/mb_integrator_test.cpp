// Ground-truth motion blur against closed forms (a black quad crossing a white wall or the sky
// under every kind of motion), brute force (a spinning bar's arc), the sharp frame and its
// velocity buffer, and its own error bars.
#include "groundtruth/mb_integrator.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <iostream>
#include <numeric>

#include "groundtruth/gbuffer.h"
#include "groundtruth/surface.h"
#include "scenes/gltf_test_writer.h"
#include "scenes/scene_library.h"
#include "support/scene_json.h"
#include "support/temp_dir.h"

namespace fxt::mb_integrator_test {
namespace {

using testing::sceneFromJson;

constexpr double kFov = 60.0;
constexpr double kExposure = 0.5;  // frames, about the shutter center 0.5

double focal(int height) { return 0.5 * height / std::tan(glm::radians(0.5 * kFov)); }

std::string num(double v) { return fmt::format("{:.17g}", v); }

// Camera at the origin looking down -z; lighting ambient only, so a surface's color is its base
// color. `objects` and the camera's motion as manifest JSON.
std::string sceneJson(int width, int height, const std::string& objects, const std::string& cameraMotion = "",
                      const std::string& background = "[0, 0, 0]") {
  return "{\"resolution\": [" + std::to_string(width) + ", " + std::to_string(height) +
         "], \"effects\": [\"motion_blur\"], \"frames_per_second\": 1, \"shutter\": {\"center\": 0.5, \"exposure\": " +
         num(kExposure) + "}, \"lighting\": {\"ambient\": 1, \"strength\": 0}, \"background\": " + background +
         ", \"camera\": {\"position\": [0, 0, 0], \"look_at\": [0, 0, -1], \"fov_y_deg\": " + num(kFov) +
         (cameraMotion.empty() ? "" : ", \"motion\": " + cameraMotion) + "}, \"objects\": [" + objects + "]}";
}

const std::string kWhiteWall =
    R"({"name": "wall", "shape": "quad", "size": [1000, 1000], "transform": {"translation": [0, 0, -10]},
        "material": {"base_color": [1, 1, 1]}})";

// A black quad at depth 4 sliding right at constant screen speed, every row covered. In
// pixels: its left edge at shutter open, its width, and its sweep over the exposure (= 2|v|);
// optionally tilted about the view axis, so that its edges cross the rows at different times.
struct SlidingQuad {
  int width = 160;
  int height = 24;
  double depth = 4.0;
  double leftAtOpen = 50.2;  // pixel centers sit >= 0.3 px from where an edge starts or stops
  double widthPx = 40.0;
  double sweepPx = 10.6;
  double tilt = 0.0;  // radians about the view axis
  static constexpr double kHalfHeight = 5.0;  // meters: far beyond the top and bottom rows

  [[nodiscard]] double metersPerPixel() const { return depth / focal(height); }
  [[nodiscard]] double worldX(double sx) const { return (sx - 0.5 * width) * metersPerPixel(); }
  // World x of the quad's center at the shutter center (the sharp frame).
  [[nodiscard]] double centerX() const { return worldX(leftAtOpen + 0.5 * sweepPx + 0.5 * widthPx); }
  [[nodiscard]] double speed() const { return sweepPx * metersPerPixel() / kExposure; }  // m/frame
  [[nodiscard]] std::string shape(const std::string& motion, double x) const {
    return R"({"name": "quad", "shape": "quad", "size": [)" + num(widthPx * metersPerPixel()) + ", " +
           num(2 * kHalfHeight) + R"(], "material": {"base_color": [0, 0, 0]}, "transform": {"translation": [)" +
           num(x) + ", 0, " + num(-depth) + "], \"rotation_deg\": [0, 0, " + num(glm::degrees(tilt)) + "]}" +
           (motion.empty() ? "" : ", \"motion\": " + motion) + "}";
  }
  // The fraction of the exposure during which the quad covers pixel (x, y)'s center. On the
  // quad's plane the center is (X, Y); the tilted rectangle's chord at height Y spans
  // (lo, hi) about its center, so it covers X while its center is in (X - hi, X - lo).
  [[nodiscard]] double coverage(int x, int y) const {
    const double X = worldX(x + 0.5), Y = (0.5 * height - (y + 0.5)) * metersPerPixel();
    const double a = 0.5 * widthPx * metersPerPixel(), c = std::cos(tilt), s = std::sin(tilt);
    double lo = (-a - Y * s) / c, hi = (a - Y * s) / c;  // |dx cos + Y sin| < a
    if (s > 0.0) {                                       // |-dx sin + Y cos| < b
      lo = std::max(lo, (Y * c - kHalfHeight) / s);
      hi = std::min(hi, (Y * c + kHalfHeight) / s);
    }
    const double travel = speed() * kExposure;
    const double u0 = std::clamp((X - hi - centerX()) / travel + 0.5, 0.0, 1.0);
    const double u1 = std::clamp((X - lo - centerX()) / travel + 0.5, 0.0, 1.0);
    return std::max(u1 - u0, 0.0);
  }
};

// The same slide as a glTF animation channel (translation keys at 0 and 1 s = frames 0 and 1).
std::string gltfSlidingQuad(const SlidingQuad& q, const testing::TempDir& dir) {
  testing::GltfWriter w;
  const auto hw = static_cast<float>(0.5 * q.widthPx * q.metersPerPixel());
  const int mesh = w.addTriangleMesh("quad", {-hw, -5, 0, hw, -5, 0, hw, 5, 0, -hw, 5, 0}, {0, 1, 2, 0, 2, 3});
  w.doc["meshes"][static_cast<std::size_t>(mesh)]["primitives"][0]["material"] = 0;
  w.doc["materials"] = nlohmann::json::array({{{"pbrMetallicRoughness", {{"baseColorFactor", {0, 0, 0, 1}}}}}});
  w.addNode({{"name", "quad"}, {"mesh", mesh}});
  w.setScene({0});
  const auto x0 = static_cast<float>(q.centerX() - 0.5 * q.speed());
  const auto x1 = static_cast<float>(q.centerX() + 0.5 * q.speed());
  const auto z = static_cast<float>(-q.depth);
  const int times = w.addScalars({0.0f, 1.0f});
  const int values = w.addData(std::vector<float>{x0, 0, z, x1, 0, z}, testing::kFloat, "VEC3", 3);
  w.doc["animations"] = nlohmann::json::array(
      {{{"samplers", {{{"input", times}, {"output", values}}}},
        {"channels", {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "translation"}}}}}}}});
  w.writeGltf(dir / "quad.gltf");
  return R"({"name": "gltf-quad", "gltf": "quad.gltf"})";
}

struct Rendered {
  Scene scene;
  EmbreeDevice device;
  std::unique_ptr<RayScene> rays;
  Image sharp;
  MbResult blurred;
  Rendered(Scene s, const MbSettings& settings) : scene(std::move(s)) {
    rays = std::make_unique<RayScene>(scene, device);
    sharp = renderGBuffer(*rays);
    blurred = MotionBlurIntegrator(*rays, settings).render();
  }
  [[nodiscard]] float color(int c, int x, int y) const { return blurred.image.at(mbchannel::kColor[c], x, y); }
  [[nodiscard]] float stderrOf(int c, int x, int y) const {
    return blurred.image.at(mbchannel::kStderrChannel[c], x, y);
  }
  // One stratum of the shutter at this pixel's sample count, 1/m = replicates / samples.
  [[nodiscard]] double stratum(int x, int y) const {
    return MbSettings{}.replicates / double(blurred.image.at(mbchannel::kSamples, x, y));
  }
};

struct CoverageCase {
  std::string name;
  Scene scene;
  std::function<double(int x, int y)> coverage;  // of pixel (x, y)'s center
  vec3 behind{1.0f};                      // the color the quad hides: the wall or the sky
};

// Every pixel: C = behind * (1 - coverage) within its error bars; pixels the quad covers for
// the whole shutter or never are exactly the sharp frame; and over all partly covered pixels,
// the summed error is consistent with the summed variances (a z-test).
void expectCoverage(const CoverageCase& k) {
  SCOPED_TRACE(k.name);
  const Rendered r(k.scene, MbSettings{});
  double errorSum = 0.0, varianceSum = 0.0;
  int partial = 0;
  for (int y = 0; y < k.scene.resolution.y; ++y) {
    for (int x = 0; x < k.scene.resolution.x; ++x) {
      const double cov = k.coverage(x, y);
      for (int c = 0; c < 3; ++c) {
        const double expected = k.behind[c] * (1.0 - cov);
        const float value = r.color(c, x, y);
        if (cov == 0.0 || cov == 1.0) {
          ASSERT_EQ(value, r.sharp.at(gbuffer::kColor[c], x, y)) << x << "," << y;
          ASSERT_EQ(value, static_cast<float>(expected)) << x << "," << y;
          continue;
        }
        // A guard against gross errors only; the statistics are judged by the z-test and the
        // honesty test. Beyond 6 sigma, it allows what no spread can show: every replicate
        // missing the same stratum of each edge, 1/m = replicates/samples.
        EXPECT_NEAR(value, expected, 6.0 * r.stderrOf(c, x, y) + 2.0 * r.stratum(x, y)) << x << "," << y << " channel " << c;
        if (k.behind[c] > 0.0f) {
          errorSum += value - expected;
          varianceSum += double(r.stderrOf(c, x, y)) * r.stderrOf(c, x, y);
          partial += c == 0;
        }
      }
    }
  }
  ASSERT_GT(partial, 10 * k.scene.resolution.y);
  const double z = errorSum / std::sqrt(varianceSum);
  EXPECT_LT(std::abs(z), 4.0) << "z = " << z;
}

TEST(MbIntegrator, SlidingQuadCoverageIsOverlapTimeOverExposure) {
  // One closed form, four kinds of motion: the object's velocity, the camera's (the quad
  // still, the camera moving the other way over a uniform wall), manifest keyframes, and a
  // glTF animation channel; the keyframed one in front of the sky instead of the wall.
  const SlidingQuad q;
  const std::string v = num(q.speed());
  const auto cov = [q](int x, int y) { return q.coverage(x, y); };
  const int w = q.width, h = q.height;
  const std::string keys = R"({"keyframes": {"keys": [{"t": 0, "translation": [)" + num(q.centerX() - 0.5 * q.speed()) +
                           ", 0, " + num(-q.depth) + R"(]}, {"t": 1, "translation": [)" +
                           num(q.centerX() + 0.5 * q.speed()) + ", 0, " + num(-q.depth) + "]}]}}";
  testing::TempDir dir;
  const std::string gltf = gltfSlidingQuad(q, dir);
  const std::vector<CoverageCase> cases = {
      {"object velocity", sceneFromJson(sceneJson(w, h, q.shape("{\"linear_velocity\": [" + v + ", 0, 0]}", q.centerX()) + "," + kWhiteWall)), cov},
      {"camera velocity", sceneFromJson(sceneJson(w, h, q.shape("", q.centerX()) + "," + kWhiteWall, "{\"linear_velocity\": [-" + v + ", 0, 0]}")), cov},
      {"keyframes over the sky", sceneFromJson(sceneJson(w, h, q.shape(keys, 0.0), "", "[0.25, 0.5, 1]")), cov, vec3(0.25f, 0.5f, 1.0f)},
      {"glTF animation channel", parseManifest(sceneJson(w, h, gltf + "," + kWhiteWall), dir / "gltf.scene.json"), cov},
  };
  for (const auto& k : cases) expectCoverage(k);
}

TEST(MbIntegrator, GrowingQuadCoverageFollowsItsScale) {
  // Scale keys at shutter open and close: a quad centered on column 80 whose half width grows
  // from 10 to 20 px covers a center |sx - 80| px away for the part of the exposure after its
  // half width passed that distance.
  const int w = 160, h = 16;
  const double mpp = 4.0 / focal(h);
  const std::string quad = R"({"name": "grower", "shape": "quad", "size": [)" + num(20 * mpp) +
                           R"(, 10], "material": {"base_color": [0, 0, 0]}, "transform": {"translation": [0, 0, -4]},
      "motion": {"keyframes": {"keys": [{"t": 0.25, "scale": [1, 1, 1]}, {"t": 0.75, "scale": [2, 1, 1]}]}}})";
  const auto cov = [](int x, int) { return 1.0 - std::clamp((std::abs(x + 0.5 - 80.0) - 10.0) / 10.0, 0.0, 1.0); };
  expectCoverage({"scale keys", sceneFromJson(sceneJson(w, h, quad + "," + kWhiteWall)), cov});
}

TEST(MbIntegrator, SpinningBarFollowsItsArc) {
  // A 2.4 x 0.16 m bar at depth 4 spinning 180 deg/frame about the view axis sweeps 90 degrees
  // over the exposure. Embree gets three quaternion time steps (a constant spin is exactly a
  // slerp); the reference is a point-in-bar test of the analytic motion at 4096 evenly spaced
  // times (midpoint rule: under 1e-3 off with at most four transitions per pixel). A linear
  // blend of the end matrices would cut the chord and shrink the bar to 71% mid-shutter.
  const int n = 64;
  const double len = 2.4, thick = 0.16, depth = 4.0, rate = kPi;  // rad/frame
  const Scene scene = sceneFromJson(sceneJson(n, n,
      R"({"name": "bar", "shape": "quad", "size": [2.4, 0.16], "transform": {"translation": [0, 0, -4]},
          "material": {"base_color": [0, 0, 0]}, "motion": {"angular_velocity_deg": [0, 0, 180]}},)" + kWhiteWall));
  const Rendered r(scene, MbSettings{});
  ASSERT_EQ(r.rays->motion(0).steps.size(), 3u) << "quaternion motion: the ends and the center";

  const double mpp = depth / focal(n);
  const int times = 4096;
  auto inBar = [&](dvec2 p) { return std::abs(p.x) < 0.5 * len && std::abs(p.y) < 0.5 * thick; };
  double maxArcVsChord = 0.0, squaredToArc = 0.0, squaredToChord = 0.0;
  int compared = 0;
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const dvec2 p((x + 0.5 - 0.5 * n) * mpp, (0.5 * n - (y + 0.5)) * mpp);  // on the bar's plane
      int arc = 0, chord = 0;
      for (int i = 0; i < times; ++i) {
        const double u = (i + 0.5) / times;
        const double angle = rate * kExposure * (u - 0.5);
        const glm::dmat2 rotation(std::cos(angle), std::sin(angle), -std::sin(angle), std::cos(angle));
        arc += inBar(glm::transpose(rotation) * p);
        const glm::dmat2 r0(std::cos(-rate * kExposure / 2), std::sin(-rate * kExposure / 2),
                            -std::sin(-rate * kExposure / 2), std::cos(-rate * kExposure / 2));
        const glm::dmat2 blend = (1.0 - u) * r0 + u * glm::transpose(r0);
        chord += inBar(glm::inverse(blend) * p);
      }
      const double expected = 1.0 - double(arc) / times;
      maxArcVsChord = std::max(maxArcVsChord, std::abs(double(arc - chord)) / times);
      if (expected < 1.0) ++compared;
      const double value = r.color(0, x, y);
      squaredToArc += (value - expected) * (value - expected);
      squaredToChord += (value - (1.0 - double(chord) / times)) * (value - (1.0 - double(chord) / times));
      EXPECT_NEAR(r.color(0, x, y), expected, 6.0 * r.stderrOf(0, x, y) + 2.0 * r.stratum(x, y) + 1e-3)
          << x << "," << y;
    }
  }
  EXPECT_GT(compared, 400);
  EXPECT_GT(maxArcVsChord, 0.15) << "the test must tell the arc from the chord";
  const double rmsToArc = std::sqrt(squaredToArc / compared), rmsToChord = std::sqrt(squaredToChord / compared);
  std::cout << "[ measured ] rms difference to the arc " << rmsToArc << ", to the chord " << rmsToChord << "\n";
  EXPECT_LT(rmsToArc, 0.005);
  EXPECT_GT(rmsToChord, 4.0 * rmsToArc);
}

TEST(MbIntegrator, BlurExtentAlongTheMotionIsTwiceTheVelocity) {
  // The sharp frame's velocity buffer says v; the ground truth's transition from wall to quad
  // (pixels strictly between 0 and 1) must be 2|v| pixels long, within a pixel, at both edges.
  SlidingQuad q;
  q.height = 8;
  q.leftAtOpen = 50.0;
  q.sweepPx = 12.0;
  const Scene scene = sceneFromJson(sceneJson(
      q.width, q.height, q.shape("{\"linear_velocity\": [" + num(q.speed()) + ", 0, 0]}", q.centerX()) + "," + kWhiteWall));
  const Rendered r(scene, MbSettings{});
  const int mid = static_cast<int>(q.leftAtOpen + 0.5 * q.sweepPx + 0.5 * q.widthPx);
  const double v = r.sharp.at(gbuffer::kVelocity[0], mid, q.height / 2);
  ASSERT_EQ(r.sharp.at(gbuffer::kObjectId, mid, q.height / 2), 0.0f);
  EXPECT_NEAR(2.0 * v, q.sweepPx, 1e-3) << "velocity = half the displacement over the exposure";
  for (int y = 0; y < q.height; ++y) {
    int leading = 0, trailing = 0;
    for (int x = 0; x < q.width; ++x) {
      const float c = r.color(0, x, y);
      if (c > 0.0f && c < 1.0f) ++(x < mid ? trailing : leading);
    }
    EXPECT_NEAR(trailing, 2.0 * std::abs(v), 1.0) << "row " << y;
    EXPECT_NEAR(leading, 2.0 * std::abs(v), 1.0) << "row " << y;
  }
}

TEST(MbIntegrator, CameraPanOverAConstantColorPlaneLeavesItUnchanged) {
  // Translating and turning over a plane that fills the view: every time sample sees the same
  // shaded color (a plane has one normal), so the average is the sharp frame exactly.
  const Scene scene = sceneFromJson(
      R"({"resolution": [48, 32], "effects": ["motion_blur"], "shutter": {"center": 0.5, "exposure": 1},
          "lighting": {"ambient": 0.3, "strength": 0.6, "to_light": [0.2, 0.5, 1]},
          "camera": {"position": [0, 0, 0], "look_at": [0, 0, -1],
                     "motion": {"linear_velocity": [0.4, 0.1, 0], "angular_velocity_deg": [0, 8, 3]}},
          "objects": [{"shape": "quad", "size": [1000, 1000], "transform": {"translation": [0, 0, -5]},
                       "material": {"base_color": [0.5, 0.25, 0.125]}}]})");
  const Rendered r(scene, MbSettings{});
  const float velocity = r.sharp.at(gbuffer::kVelocity[0], 24, 16);
  ASSERT_GT(std::abs(velocity), 1.0f) << "the camera does move";
  for (int c = 0; c < 3; ++c) {
    auto sharp = r.sharp.channel(gbuffer::kColor[c]);
    auto blurred = r.blurred.image.channel(mbchannel::kColor[c]);
    for (std::size_t i = 0; i < sharp.size(); ++i) ASSERT_EQ(blurred[i], sharp[i]) << "pixel " << i;
  }
}

TEST(MbIntegrator, TranslatingCameraTracesTheRaysOfACameraBuiltPerSample) {
  // suzanne's camera pans (a translation only): the integrator keeps each pixel's direction
  // and moves the origin alone. Against the camera built at every sample's time, through the
  // same estimator and the same Embree and shading calls: the same bits.
  Scene scene = loadScene("suzanne");
  scene.resolution = {48, 27};
  ASSERT_FALSE(scene.nodeStaticWithin(scene.camera.node, scene.shutter.open(), scene.shutter.close()));
  ASSERT_TRUE(scene.nodeOnlyTranslatesWithin(scene.camera.node, scene.shutter.open(), scene.shutter.close()));
  EmbreeDevice device;
  const RayScene rays(scene, device);
  MbSettings s;
  s.minSamples = s.maxSamples = 32;
  const MotionBlurIntegrator mb(rays, s);
  auto perSample = [&](int x, int y, double t) {
    const Ray ray = PinholeCamera(scene, t).ray(x + 0.5, y + 0.5);
    const auto hit = rays.intersect(ray.origin, ray.direction, t);
    return hit ? shade(scene, evaluateSurface(rays, *hit, ray.origin, ray.direction, t)) : scene.background;
  };
  int moving = 0;
  for (int y = 0; y < 27; y += 2) {
    for (int x = 0; x < 48; x += 3) {
      const std::uint32_t seed = MotionBlurIntegrator::pixelSeed(s.seed, x, y);
      const MbEstimate e = mb.estimate(x + 0.5, y + 0.5, seed);
      const MbEstimate reference =
          estimateShutterAverage(s, seed, [&](std::span<const double> fractions, std::span<dvec3> colors) {
            for (std::size_t i = 0; i < fractions.size(); ++i) {
              colors[i] = dvec3(perSample(x, y, scene.shutter.open() + scene.shutter.exposure * fractions[i]));
            }
          });
      moving += e.maxStderr() > 0.0 ? 1 : 0;
      ASSERT_EQ(e.samples, reference.samples);
      for (int c = 0; c < 3; ++c) {
        ASSERT_EQ(e.color[c], reference.color[c]) << x << "," << y;
        ASSERT_EQ(e.stderr[c], reference.stderr[c]) << x << "," << y;
      }
      ASSERT_EQ(mb.radiance(x + 0.5, y + 0.5, 0.3), perSample(x, y, 0.3)) << x << "," << y;
    }
  }
  EXPECT_GT(moving, 50) << "most pixels see the pan";
}

TEST(MbIntegrator, TranslatingCamerasKeepTheirAxesBitForBit) {
  // What the integrator's translating camera rests on, under a turned and scaled parent: the
  // camera built at any time has the center camera's ray directions and NodeOrigin's origin.
  Scene scene;
  scene.resolution = {64, 36};
  Node rig;
  rig.track.rest.rotation = glm::angleAxis(0.7, glm::normalize(dvec3(1, 2, -0.5)));
  rig.track.rest.scale = {1.5, 0.75, 2.0};
  rig.track.rest.translation = {-3.25, 0.5, 4096.0};
  rig.track.translationKeys.times = {0.0, 0.6, 1.0};
  rig.track.translationKeys.values = {{0, 0, 0}, {0.3, -0.1, 2.0}, {-1.0, 0.25, 0.5}};
  Node camera;
  camera.parent = scene.addNode(rig);
  camera.track.rest.rotation = glm::angleAxis(-1.1, glm::normalize(dvec3(0.2, 1, 0.3)));
  camera.track.linearVelocity = {0.15, 0.02, -0.3};
  scene.camera.node = scene.addNode(camera);
  ASSERT_TRUE(scene.nodeOnlyTranslatesWithin(scene.camera.node, 0.25, 0.75));
  const PinholeCamera center(scene, 0.5);
  const NodeOrigin cameraOrigin(scene, scene.camera.node);
  for (int i = 0; i <= 32; ++i) {
    const double t = 0.25 + 0.5 * i / 32.0;
    const PinholeCamera at(scene, t);
    const dvec3 origin = cameraOrigin.at(t);
    for (const dvec2 p : {dvec2(0.5, 0.5), dvec2(63.5, 35.5), dvec2(31.25, 17.75), dvec2(7.5, 30.5)}) {
      const Ray a = at.ray(p.x, p.y), b = center.ray(p.x, p.y);
      for (int c = 0; c < 3; ++c) {
        ASSERT_EQ(a.direction[c], b.direction[c]) << "t " << t;
        ASSERT_EQ(a.origin[c], origin[c]) << "t " << t;
      }
    }
  }
}

TEST(MbIntegrator, StaticSceneIntegratesToTheSharpFrameBitForBit) {
  // Textured, lit, with sky and coplanar faces: integrating a still shutter reproduces the
  // G-buffer's color exactly, so the integrator shades and traces as the sharp frame does
  // (Embree's packet kernel, for one, breaks the decal's coplanar tie the other way).
  Scene scene = loadScene("hard-cases");
  scene.resolution = {64, 36};
  for (auto& node : scene.nodes) {  // keep every pose of the sharp frame, drop the motion
    node.track.linearVelocity = node.track.angularVelocity = dvec3(0.0);
  }
  ASSERT_FALSE(scene.hasMotion());
  MbSettings s;
  s.maxSamples = 64;
  const Rendered r(scene, s);
  EXPECT_EQ(r.blurred.stats.stillPixels, 64u * 36u) << "nothing moves: every pixel is still";
  // The same through the full integration, which render() skips for still pixels.
  const MotionBlurIntegrator mb(*r.rays, s);
  for (int y = 0; y < 36; ++y) {
    for (int x = 0; x < 64; ++x) {
      const MbEstimate e = mb.estimate(x + 0.5, y + 0.5, MotionBlurIntegrator::pixelSeed(s.seed, x, y));
      for (int c = 0; c < 3; ++c) {
        ASSERT_EQ(static_cast<float>(e.color[c]), r.sharp.at(gbuffer::kColor[c], x, y)) << x << "," << y;
        ASSERT_EQ(r.color(c, x, y), r.sharp.at(gbuffer::kColor[c], x, y)) << x << "," << y;
      }
    }
  }
}

TEST(MbIntegrator, VanishingExposureConvergesToTheSharpFrame) {
  // The shutter average over [c - e/2, c + e/2] tends to the sharp frame at t = c as e -> 0;
  // integrating the wrong interval (e.g. [0, e]) would show the block 0.3 m away.
  Scene scene = loadScene("cornell-box");
  scene.resolution = {64, 36};
  MbSettings s;
  s.exposure = 1e-6;
  s.maxSamples = 64;
  const Rendered r(withMbShutter(scene, s), s);
  int differing = 0;
  for (int c = 0; c < 3; ++c) {
    auto sharp = r.sharp.channel(gbuffer::kColor[c]);
    auto blurred = r.blurred.image.channel(mbchannel::kColor[c]);
    for (std::size_t i = 0; i < sharp.size(); ++i) differing += std::abs(blurred[i] - sharp[i]) > 1e-4f;
  }
  EXPECT_LE(differing, 3) << "at most a silhouette pixel or so: float time steps vs the exact center";
}

TEST(MbIntegrator, StandardErrorIsHonest) {
  // Against the closed form of a sliding quad, tilted so that its edges cross each row at a
  // different phase of the time strata: the fraction of partly covered pixels whose true error
  // lies within two reported standard errors. Were the 16 replicate means normal, error /
  // stderr would follow Student's t with 15 degrees of freedom: P(|t| < 2) = 0.936. They are
  // not quite (a single edge leaves one random stratum per replicate: two values), which the
  // floor for agreeing replicates makes up for (mb_estimator.h); the ratio of the rms reported
  // stderr to the rms true error says whether the variance is right on average.
  SlidingQuad q;
  q.height = 96;
  q.tilt = 0.1;
  const Scene scene = sceneFromJson(sceneJson(
      q.width, q.height, q.shape("{\"linear_velocity\": [" + num(q.speed()) + ", 0, 0]}", q.centerX()) + "," + kWhiteWall));
  const Rendered r(scene, MbSettings{});
  int within = 0, counted = 0;
  double err2 = 0.0, se2 = 0.0;
  for (int y = 0; y < q.height; ++y) {
    for (int x = 0; x < q.width; ++x) {
      const double cov = q.coverage(x, y);
      if (cov == 0.0 || cov == 1.0) continue;  // exact either way: says nothing about error bars
      ++counted;
      const double err = r.color(0, x, y) - (1.0 - cov), se = r.stderrOf(0, x, y);
      within += std::abs(err) <= 2.0 * se;
      err2 += err * err;
      se2 += se * se;
    }
  }
  const double fraction = double(within) / counted;
  std::cout << "[ measured ] within 2 sigma: " << fraction << " of " << counted
            << " pixels; rms stderr / rms error " << std::sqrt(se2 / err2) << "\n";
  EXPECT_GT(counted, 1500);
  // The full floor where replicates agree (the design mb_estimator.h rejects) measures 0.952
  // and 1.06 here: the tolerances sit inside those gaps (StatisticsPower has the tighter test).
  EXPECT_NEAR(fraction, 0.936, 0.013);
  EXPECT_NEAR(std::sqrt(se2 / err2), 1.0, 0.04);
}

TEST(MbIntegrator, AdaptiveSamplesReachTheTargetOrTheBudget) {
  // Pixels no moving geometry can reach take one ray; pixels it might reach but nothing
  // crosses stop where the resolution floor meets the target (at n = 896: rounds of 7, 14,
  // 28, 56 per replicate), the block's edges at 448 or more (stratified, their error falls as
  // 1 / n too, and their floor is lower). Each
  // half of a pixel's replicates stops
  // within sqrt(2) of the target and is read where the other stopped (stopping_rule.h), so a
  // pixel whose halves stopped apart claims up to about 1.6 times the target.
  Scene scene = loadScene("cornell-box");
  scene.resolution = {48, 27};
  MbSettings s;
  s.targetStderr = 0.002;
  s.maxSamples = 4096;
  const Rendered r(scene, s);
  auto se = r.blurred.image.channel(mbchannel::kStderr);
  auto n = r.blurred.image.channel(mbchannel::kSamples);
  int still = 0, integrated = 0;
  for (std::size_t i = 0; i < se.size(); ++i) {
    still += n[i] == 1.0f;
    integrated += n[i] > 1.0f;
    if (n[i] > 1.0f) {
      // The floor of replicates that saw an edge is 0.53 of the unit step's (mb_estimator.h).
      EXPECT_GE(n[i], 448.0f) << "no pixel stops before its floor meets the target";
    }
    if (n[i] == 1.0f) {
      EXPECT_EQ(se[i], 0.0f);
    }
    if (n[i] < 4096.0f) {
      EXPECT_LE(se[i], 1.6 * s.targetStderr) << "pixel " << i;
    }
    for (int c = 0; c < 3; ++c) EXPECT_LE(r.blurred.image.channel(mbchannel::kStderrChannel[c])[i], se[i]);
  }
  EXPECT_EQ(static_cast<std::uint64_t>(still), r.blurred.stats.stillPixels);
  EXPECT_GT(still, static_cast<int>(se.size()) / 2);
  EXPECT_GT(integrated, 40) << "the block's swept box holds pixels it may cross";
  // One center ray per pixel decides whether it is still; integrated pixels then add theirs.
  const auto rays = static_cast<std::uint64_t>(std::accumulate(n.begin(), n.end(), 0.0)) - still;
  EXPECT_EQ(r.blurred.stats.rays, se.size() + rays);
}

TEST(MbIntegrator, StillPixelsAreWhatIntegratingThemGives) {
  // The short cut for pixels outside every moving instance's swept box must change nothing:
  // integrating them in full gives the same bits (cornell-box has no coplanar ties for the
  // time-dependent traversal order to break differently).
  Scene scene = loadScene("cornell-box");
  scene.resolution = {64, 36};
  MbSettings s;
  s.maxSamples = 256;
  const Rendered r(scene, s);
  const MotionBlurIntegrator mb(*r.rays, s);
  int checked = 0;
  for (int y = 0; y < 36; ++y) {
    for (int x = 0; x < 64; ++x) {
      if (r.blurred.image.at(mbchannel::kSamples, x, y) != 1.0f) continue;
      ++checked;
      const MbEstimate e = mb.estimate(x + 0.5, y + 0.5, MotionBlurIntegrator::pixelSeed(s.seed, x, y));
      for (int c = 0; c < 3; ++c) ASSERT_EQ(static_cast<float>(e.color[c]), r.color(c, x, y)) << x << "," << y;
      ASSERT_NEAR(e.maxStderr(), std::sqrt(s.replicates / 6.0) / e.samples, 1e-12) << "nothing crossed it in any sample";
    }
  }
  EXPECT_GT(checked, 64 * 36 / 2);
}

TEST(MbIntegrator, BitIdenticalAcrossThreadCounts) {
  for (const char* name : {"cornell-box", "suzanne"}) {
    SCOPED_TRACE(name);
    Scene scene = loadScene(name);
    scene.resolution = {48, 27};
    EmbreeDevice device;
    RayScene rays(scene, device);
    MbSettings s;
    s.maxSamples = 512;
    MbResult one, two;
    {
      tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
      one = MotionBlurIntegrator(rays, s).render();
    }
    {
      tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
      two = MotionBlurIntegrator(rays, s).render();
    }
    EXPECT_EQ(one.stats.rays, two.stats.rays);
    ASSERT_EQ(one.image.channelNames(), two.image.channelNames());
    for (const auto& c : one.image.channelNames()) {
      auto a = one.image.channel(c);
      auto b = two.image.channel(c);
      EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size_bytes()), 0) << c;
    }
  }
}

TEST(MbSettings, BadValuesAreNamed) {
  auto message = [](const MbSettings& s) {
    try {
      s.validate();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  MbSettings s;
  s.exposure = 1.5;
  EXPECT_NE(message(s).find("exposure 1.5"), std::string::npos) << message(s);
  s.exposure = std::nan("");
  EXPECT_NE(message(s).find("exposure"), std::string::npos) << message(s);
  s = MbSettings{};
  s.replicates = 1;
  EXPECT_NE(message(s).find("replicates 1"), std::string::npos) << message(s);
  s = MbSettings{};
  s.minSamples = 8;
  EXPECT_NE(message(s).find("min samples 8"), std::string::npos) << message(s);
  s = MbSettings{};
  s.maxSamples = 1 << 25;
  EXPECT_NE(message(s).find("max samples"), std::string::npos) << message(s);
  s = MbSettings{};
  s.targetStderr = -0.1;
  EXPECT_NE(message(s).find("target stderr"), std::string::npos) << message(s);
  EXPECT_EQ(message(MbSettings{}), "no error");
}

}  // namespace
}  // namespace fxt::mb_integrator_test
