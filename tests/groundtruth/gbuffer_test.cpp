// Analytic checks of the G-buffer: depths of planes, normals of known shapes, velocities of
// known motions, and determinism across thread counts.
#include "groundtruth/gbuffer.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>

#include "groundtruth/pinhole_camera.h"
#include "scenes/scene_library.h"
#include "support/scene_json.h"

namespace fxt::gbuffer_test {
namespace {

using testing::sceneFromJson;

constexpr int kW = 96;
constexpr int kH = 64;
constexpr double kFov = 60.0;

double focal() { return 0.5 * kH / std::tan(glm::radians(0.5 * kFov)); }

// Camera at the origin looking down -z, the objects and shutter given as JSON.
std::string sceneAtOrigin(const std::string& objects, const std::string& cameraMotion = "",
                          const std::string& shutter = R"({"center": 0.5, "exposure": 0.5})") {
  return R"({"resolution": [96, 64], "effects": ["ao", "motion_blur"], "shutter": )" + shutter +
         R"(, "camera": {"position": [0, 0, 0], "look_at": [0, 0, -1], "fov_y_deg": 60)" +
         (cameraMotion.empty() ? "" : ", \"motion\": " + cameraMotion) +
         R"(}, "objects": [)" + objects + "]}";
}

Image render(const Scene& scene) {
  EmbreeDevice device;
  RayScene rays(scene, device);
  return renderGBuffer(rays);
}

TEST(GBuffer, PlaneSeenHeadOnHasConstantDepth) {
  const Scene scene = sceneFromJson(sceneAtOrigin(
      R"({"shape": "quad", "size": [1000, 1000], "transform": {"translation": [0, 0, -5]}})"));
  const Image g = render(scene);
  for (int y = 0; y < kH; y += 7) {
    for (int x = 0; x < kW; x += 5) {
      EXPECT_NEAR(g.at(gbuffer::kDepth, x, y), 5.0, 5.0 * 1e-6) << x << "," << y;
      EXPECT_EQ(g.at(gbuffer::kNormal[2], x, y), 1.0f);
      EXPECT_EQ(g.at(gbuffer::kObjectId, x, y), 0.0f);
    }
  }
}

TEST(GBuffer, FloorDepthFollowsTheClosedForm) {
  // Floor y = -1 seen from the origin: the ray through row py has camera-space slope
  // (H/2 - py) / f, so it meets the floor at linear depth f / (py - H/2).
  const Scene scene = sceneFromJson(sceneAtOrigin(
      R"({"shape": "plane", "size": [10000, 10000], "transform": {"translation": [0, -1, 0]}})"));
  const Image g = render(scene);
  for (int y = kH / 2 + 1; y < kH; y += 3) {
    const double expected = focal() / (y + 0.5 - 0.5 * kH);
    for (int x = 0; x < kW; x += 11) {
      EXPECT_NEAR(g.at(gbuffer::kDepth, x, y), expected, expected * 2e-6) << x << "," << y;
      EXPECT_NEAR(g.at(gbuffer::kNormal[1], x, y), 1.0, 1e-7);
    }
  }
  for (int x = 0; x < kW; x += 11) {
    EXPECT_TRUE(std::isinf(g.at(gbuffer::kDepth, x, 0))) << "rows above the horizon see sky";
    EXPECT_EQ(g.at(gbuffer::kObjectId, x, 0), -1.0f);
  }
}

TEST(GBuffer, TiltedPlaneDepthFollowsTheClosedForm) {
  // A wall through (0, 0, -5) turned 30 degrees about y: normal n = (sin 30, 0, cos 30).
  // The ray with camera direction d = (a, b, -1) meets it at depth (n . p0) / (n . d).
  const Scene scene = sceneFromJson(sceneAtOrigin(
      R"({"shape": "quad", "size": [1000, 1000],
          "transform": {"translation": [0, 0, -5], "rotation_deg": [0, 30, 0]}})"));
  const Image g = render(scene);
  const dvec3 n(std::sin(glm::radians(30.0)), 0.0, std::cos(glm::radians(30.0)));
  const dvec3 p0(0, 0, -5);
  for (int y = 0; y < kH; y += 9) {
    for (int x = 0; x < kW; x += 7) {
      const dvec3 d((x + 0.5 - 0.5 * kW) / focal(), (0.5 * kH - (y + 0.5)) / focal(), -1.0);
      const double expected = glm::dot(n, p0) / glm::dot(n, d);
      EXPECT_NEAR(g.at(gbuffer::kDepth, x, y), expected, expected * 2e-6) << x << "," << y;
      EXPECT_NEAR(g.at(gbuffer::kNormal[0], x, y), n.x, 1e-6);
      EXPECT_NEAR(g.at(gbuffer::kNormal[2], x, y), n.z, 1e-6);
    }
  }
}

TEST(GBuffer, NormalsOfBoxAreAxesAndOfSphereAreRadial) {
  const Scene scene = sceneFromJson(sceneAtOrigin(
      R"({"shape": "box", "size": [1, 1, 1],
          "transform": {"translation": [-1.2, 0, -4], "rotation_deg": [0, 0, 0]}},
         {"shape": "sphere", "radius": 1, "segments": 256, "transform": {"translation": [1.2, 0, -5]}})"));
  const Image g = render(scene);
  int boxPixels = 0, spherePixels = 0;
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      const float id = g.at(gbuffer::kObjectId, x, y);
      const dvec3 n(g.at(gbuffer::kNormal[0], x, y), g.at(gbuffer::kNormal[1], x, y),
                    g.at(gbuffer::kNormal[2], x, y));
      if (id == 0.0f) {
        ++boxPixels;
        // One component is +-1, the others 0; and it faces the camera.
        const dvec3 a = glm::abs(n);
        EXPECT_NEAR(std::max({a.x, a.y, a.z}), 1.0, 1e-6);
        EXPECT_NEAR(a.x + a.y + a.z, 1.0, 1e-6);
      } else if (id == 1.0f) {
        ++spherePixels;
        const dvec3 p(g.at(gbuffer::kPosition[0], x, y), g.at(gbuffer::kPosition[1], x, y),
                      g.at(gbuffer::kPosition[2], x, y));
        const dvec3 radial = glm::normalize(p - dvec3(1.2, 0, -5));
        // A 256-segment tessellation is within pi/256 of the true normal.
        EXPECT_GT(glm::dot(n, radial), std::cos(kPi / 256 * 1.5)) << x << "," << y;
        EXPECT_NEAR(glm::length(p - dvec3(1.2, 0, -5)), 1.0, 1e-3);
      }
      if (id >= 0.0f) {
        // Every normal faces the camera at the origin.
        const dvec3 p(g.at(gbuffer::kPosition[0], x, y), g.at(gbuffer::kPosition[1], x, y),
                      g.at(gbuffer::kPosition[2], x, y));
        EXPECT_LT(glm::dot(n, p), 0.0);
      }
    }
  }
  EXPECT_GT(boxPixels, 50);
  EXPECT_GT(spherePixels, 100);
}

TEST(GBuffer, TranslatingObjectHasTheExpectedScreenVelocity) {
  // 0.2 m/frame along x at depth 5 over an exposure of 0.5 frames moves the image by
  // f * 0.1 / 5 pixels; the velocity buffer holds half of that.
  const Scene scene = sceneFromJson(sceneAtOrigin(
      R"({"shape": "quad", "size": [2, 2], "transform": {"translation": [0, 0, -5]},
          "motion": {"linear_velocity": [0.2, 0, 0]}},
         {"shape": "quad", "size": [1000, 1000], "transform": {"translation": [0, 0, -50]}})"));
  const Image g = render(scene);
  const double expected = focal() * 0.2 * 0.5 / 5.0 / 2.0;
  int moving = 0, still = 0;
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      const float id = g.at(gbuffer::kObjectId, x, y);
      if (id == 0.0f) {
        ++moving;
        EXPECT_NEAR(g.at(gbuffer::kVelocity[0], x, y), expected, 1e-4);
        EXPECT_NEAR(g.at(gbuffer::kVelocity[1], x, y), 0.0, 1e-4);
      } else {
        ++still;
        EXPECT_EQ(g.at(gbuffer::kVelocity[0], x, y), 0.0f);
        EXPECT_EQ(g.at(gbuffer::kVelocity[1], x, y), 0.0f);
      }
    }
  }
  EXPECT_GT(moving, 50);
  EXPECT_GT(still, 50);
}

TEST(GBuffer, CameraTranslationMovesAStaticPlaneUniformly) {
  const Scene scene = sceneFromJson(sceneAtOrigin(
      R"({"shape": "quad", "size": [1000, 1000], "transform": {"translation": [0, 0, -5]}})",
      R"({"linear_velocity": [0.3, 0, 0]})"));
  const Image g = render(scene);
  const double expected = -focal() * 0.3 * 0.5 / 5.0 / 2.0;  // the image moves against the camera
  for (int y = 0; y < kH; y += 5) {
    for (int x = 0; x < kW; x += 5) {
      EXPECT_NEAR(g.at(gbuffer::kVelocity[0], x, y), expected, 1e-4);
      EXPECT_NEAR(g.at(gbuffer::kVelocity[1], x, y), 0.0, 1e-4);
    }
  }
}

TEST(GBuffer, CameraYawMovesTheSkyByTheProjectedAngle) {
  // Turning left at w rad/frame: the direction at the image center lands at f*tan(+-w e/2),
  // so the center pixel's velocity is f * tan(w e / 2) to the right; off center it is the
  // exact projection of the same direction.
  const double w = glm::radians(10.0);
  const Scene scene =
      sceneFromJson(sceneAtOrigin(R"({"shape": "quad", "size": [1, 1], "transform": {"translation": [0, 100, -5]}})",
                                  R"({"angular_velocity_deg": [0, 10, 0]})"));
  const Image g = render(scene);
  const int cx = kW / 2, cy = kH / 2;
  // Pixel centers sit half a pixel off the image center: use the exact angle of that pixel.
  const double ax = std::atan((cx + 0.5 - 0.5 * kW) / focal());
  const double expected = 0.5 * focal() * (std::tan(ax + w * 0.25) - std::tan(ax - w * 0.25));
  EXPECT_NEAR(g.at(gbuffer::kVelocity[0], cx, cy), expected, 1e-3);
  EXPECT_NEAR(g.at(gbuffer::kVelocity[0], cx, cy), focal() * std::tan(w * 0.25), 0.02);
  EXPECT_TRUE(std::isinf(g.at(gbuffer::kDepth, cx, cy)));
}

TEST(GBuffer, StaticSceneAndCameraHaveExactlyZeroVelocity) {
  for (const char* shutter : {R"({"center": 0.5, "exposure": 0.5})", R"({"center": 0.5, "exposure": 0.0})"}) {
    const Scene scene = sceneFromJson(sceneAtOrigin(
        R"({"shape": "sphere", "radius": 1, "transform": {"translation": [0, 0, -4]}})", "", shutter));
    const Image g = render(scene);
    for (int c = 0; c < 2; ++c) {
      for (float v : g.channel(gbuffer::kVelocity[c])) ASSERT_EQ(v, 0.0f);
    }
  }
}

TEST(GBuffer, ZeroExposureHasZeroVelocityEvenWhenThingsMove) {
  const Scene scene = sceneFromJson(sceneAtOrigin(
      R"({"shape": "quad", "size": [1000, 1000], "transform": {"translation": [0, 0, -5]},
          "motion": {"linear_velocity": [1, 0, 0]}})",
      R"({"linear_velocity": [0, 1, 0]})", R"({"center": 0.5, "exposure": 0.0})"));
  const Image g = render(scene);
  for (float v : g.channel(gbuffer::kVelocity[0])) ASSERT_EQ(v, 0.0f);
}

TEST(GBuffer, FarFromTheOriginHitsStayOnTheSurface) {
  Scene scene = loadScene("hard-cases");
  scene.resolution = {160, 90};
  const Image g = render(scene);
  int floorPixels = 0;
  for (int y = 0; y < 90; ++y) {
    for (int x = 0; x < 160; ++x) {
      if (g.at(gbuffer::kObjectId, x, y) != 0.0f) continue;  // the floor is object 0
      ++floorPixels;
      EXPECT_NEAR(g.at(gbuffer::kPosition[1], x, y), 0.0, 1e-3);
      EXPECT_NEAR(g.at(gbuffer::kNormal[1], x, y), 1.0, 1e-6);
    }
  }
  EXPECT_GT(floorPixels, 1000);
}

TEST(GBuffer, BitIdenticalAcrossThreadCounts) {
  for (const char* name : {"hard-cases", "suzanne"}) {
    SCOPED_TRACE(name);
    Scene scene = loadScene(name);
    scene.resolution = {128, 72};
    Image one, two;
    {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
      one = render(scene);
    }
    {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
      two = render(scene);
    }
    ASSERT_EQ(one.channelNames(), two.channelNames());
    for (const auto& c : one.channelNames()) {
      auto a = one.channel(c);
      auto b = two.channel(c);
      EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(float)), 0) << c;
    }
  }
}

TEST(GBuffer, EveryValueIsFiniteExceptSkyDepth) {
  for (const auto& entry : builtinScenes()) {
    SCOPED_TRACE(entry.name);
    Scene scene = loadScene(entry.name);
    scene.resolution = {64, 36};
    const Image g = render(scene);
    for (const auto& c : g.channelNames()) {
      auto plane = g.channel(c);
      for (std::size_t i = 0; i < plane.size(); ++i) {
        if (c == gbuffer::kDepth && std::isinf(plane[i])) continue;
        ASSERT_TRUE(std::isfinite(plane[i])) << c << " at " << i;
      }
    }
  }
}

}  // namespace
}  // namespace fxt::gbuffer_test
