// The table of static instances' normals (StaticNormals) against each hit's own evaluation.
#include "groundtruth/surface.h"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <random>

#include "support/scene_json.h"

namespace fxt::surface_test {
namespace {

// A static floor and box, a static quad turned away from the camera (every hit on it turns its
// normal round), and a spinning bar; lit, so that the normal shows in the color.
Scene mixedScene() {
  return testing::sceneFromJson(R"({"resolution": [64, 48], "effects": ["motion_blur"],
    "shutter": {"center": 0.5, "exposure": 0.5},
    "lighting": {"ambient": 0.2, "strength": 0.8, "to_light": [0.3, 1, 0.5]},
    "camera": {"position": [0.3, 1.2, 4], "look_at": [0, 0.4, 0], "fov_y_deg": 55},
    "objects": [
      {"name": "floor", "shape": "plane", "size": [20, 20], "material": {"base_color": [0.8, 0.7, 0.6]}},
      {"name": "box", "shape": "box", "size": [1, 0.8, 1.2],
       "transform": {"translation": [0.2, 0.4, -0.5], "rotation_deg": [10, 35, -5]},
       "material": {"base_color": [0.2, 0.5, 0.9]}},
      {"name": "back", "shape": "quad", "size": [1.5, 1],
       "transform": {"translation": [-1.2, 0.6, -0.2], "rotation_deg": [15, 160, 0]},
       "material": {"base_color": [0.6, 0.9, 0.3]}},
      {"name": "bar", "shape": "quad", "size": [2.4, 0.3], "transform": {"translation": [0, 0.8, 1]},
       "material": {"base_color": [0.9, 0.1, 0.1]}, "motion": {"angular_velocity_deg": [0, 0, 120]}}]})");
}

bool sameBits(const vec3& a, const vec3& b) {
  for (int c = 0; c < 3; ++c) {
    if (std::bit_cast<std::uint32_t>(a[c]) != std::bit_cast<std::uint32_t>(b[c])) return false;
  }
  return true;
}

TEST(StaticNormals, ShadeHitWithTheTableIsShadeHitBitForBit) {
  const Scene scene = mixedScene();
  EmbreeDevice device;
  const RayScene rays(scene, device);
  const StaticNormals normals(rays);
  const PinholeCamera camera(scene, scene.shutter.center);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> px(0.0, 64.0), py(0.0, 48.0), time(0.25, 0.75);
  int fromTable = 0, moving = 0, turned = 0;
  for (int i = 0; i < 4000; ++i) {
    const double t = i % 3 == 0 ? scene.shutter.center : time(rng);
    const Ray ray = camera.ray(px(rng), py(rng));
    const auto hit = rays.intersect(ray.origin, ray.direction, t);
    if (!hit) continue;
    const dvec3* n = normals.find(hit->instance, hit->primitive);
    const bool tabled = n != nullptr;
    fromTable += tabled ? 1 : 0;
    moving += rays.motion(hit->instance).steps.size() > 1 ? 1 : 0;
    EXPECT_EQ(tabled, rays.motion(hit->instance).steps.size() == 1) << "instance " << hit->instance;
    const vec3 a = shadeHit(rays, normals, *hit, ray.direction, t), b = shadeHit(rays, *hit, ray.direction, t);
    ASSERT_TRUE(sameBits(a, b)) << "ray " << i << ", instance " << hit->instance << ", t " << t;
    // And the full surface evaluation, which the G-buffer uses: its normal is the table's,
    // turned to the ray, to the bit.
    const SurfacePoint point = evaluateSurface(rays, *hit, ray.origin, ray.direction, t);
    ASSERT_TRUE(sameBits(a, shade(scene, point)));
    if (n) {
      const dvec3 facing = glm::dot(*n, ray.direction) > 0.0 ? -*n : *n;
      turned += facing != *n ? 1 : 0;
      for (int c = 0; c < 3; ++c) {
        ASSERT_EQ(std::bit_cast<std::uint64_t>(facing[c]), std::bit_cast<std::uint64_t>(point.normal[c]))
            << "ray " << i << ", instance " << hit->instance << ", primitive " << hit->primitive;
      }
    }
  }
  EXPECT_GT(turned, 100) << "the turned-away quad";
  EXPECT_GT(fromTable, 1000);
  EXPECT_GT(moving, 100) << "the spinning bar takes the per-hit path";
}

TEST(StaticNormals, InstancesPastTheBudgetAreLeftOut) {
  const Scene scene = mixedScene();
  EmbreeDevice device;
  const RayScene rays(scene, device);
  const StaticNormals none(rays, 0);
  const StaticNormals all(rays);
  for (int instance = 0; instance < static_cast<int>(scene.instances.size()); ++instance) {
    EXPECT_EQ(none.find(instance, 0), nullptr);
    EXPECT_EQ(all.find(instance, 0) != nullptr, rays.motion(instance).steps.size() == 1) << instance;
  }
}

}  // namespace
}  // namespace fxt::surface_test
