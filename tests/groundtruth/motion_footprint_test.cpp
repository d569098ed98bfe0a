// The swept boxes of moving instances: they must hold the geometry Embree traces at every
// time of the shutter (or a still pixel would hide motion), and stay tight enough to matter.
#include "groundtruth/motion_footprint.h"

#include <gtest/gtest.h>

#include "scenes/scene_library.h"
#include "support/scene_json.h"

namespace fxt::motion_footprint_test {
namespace {

bool inside(const Box& b, const dvec3& p) {
  return glm::all(glm::greaterThanEqual(p, b.lo)) && glm::all(glm::lessThanEqual(p, b.hi));
}

// Every vertex of every moving instance, at 2001 times over the shutter, under the transform
// Embree interpolates; returns the tightest box of what was seen, per instance.
std::vector<Box> expectHeld(const Scene& scene) {
  EmbreeDevice device;
  RayScene rays(scene, device);
  const MotionFootprint footprint(rays);
  std::vector<Box> seen;
  std::size_t box = 0;
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    const MotionSteps& steps = rays.motion(static_cast<int>(i));
    if (steps.steps.size() < 2) continue;
    EXPECT_LT(box, footprint.boxes().size());
    const Box& b = footprint.boxes()[box++];
    Box& s = seen.emplace_back();
    const Mesh& mesh = scene.meshes[static_cast<std::size_t>(scene.instances[i].mesh)];
    for (int k = 0; k <= 2000; ++k) {
      const double t = scene.shutter.open() + scene.shutter.exposure * k / 2000.0;
      const dmat4 m = steps.at(t);
      for (const auto& p : mesh.positions) {
        const dvec3 w(m * dvec4(dvec3(p), 1.0));
        s.extend(w);
        EXPECT_TRUE(inside(b, w)) << scene.instances[i].name << " at t = " << t;
      }
    }
  }
  EXPECT_EQ(box, footprint.boxes().size());
  return seen;
}

TEST(MotionFootprint, SweptBoxesHoldTheTracedGeometryAtEveryTime) {
  for (const char* name : {"cornell-box", "suzanne", "boombox", "hard-cases"}) {
    SCOPED_TRACE(name);
    expectHeld(loadScene(name));
  }
}

TEST(MotionFootprint, FastOrbitAndScaleKeysAreHeld) {
  // A box on a 3 m arm of a parent turning 200 degrees over the shutter (many time steps, a
  // path far from its chord), and a keyed scale: the corners between samples must stay inside.
  Scene scene = testing::sceneFromJson(R"({"effects": ["motion_blur"], "shutter": {"center": 0.5, "exposure": 1},
    "camera": {"position": [0, 0, 10], "look_at": [0, 0, 0]},
    "objects": [{"name": "hub", "shape": "box", "size": [0.2, 0.2, 0.2], "motion": {"angular_velocity_deg": [0, 0, 200]}},
                {"name": "grower", "shape": "box", "size": [1, 1, 1], "transform": {"translation": [0, 5, 0]},
                 "motion": {"keyframes": {"keys": [{"t": 0, "scale": 0.5}, {"t": 1, "scale": 2}]}}}]})");
  Node arm;
  arm.parent = scene.instances[0].node;
  arm.track.rest.translation = {3, 0, 0};
  const int node = scene.addNode(arm);
  scene.instances.push_back({"orbiter", scene.instances[0].mesh, node});
  const std::vector<Box> seen = expectHeld(scene);
  ASSERT_EQ(seen.size(), 3u);
}

TEST(MotionFootprint, BoxesAreTightEnoughToCull) {
  // Slack over the seen extent stays small: the speed bound times half the sample spacing.
  const Scene scene = loadScene("cornell-box");
  const std::vector<Box> seen = expectHeld(scene);
  EmbreeDevice device;
  RayScene rays(scene, device);
  const MotionFootprint footprint(rays);
  ASSERT_EQ(footprint.boxes().size(), 1u) << "only the small block moves";
  const dvec3 extra = (footprint.boxes()[0].hi - footprint.boxes()[0].lo) - (seen[0].hi - seen[0].lo);
  EXPECT_LT(glm::length(extra), 0.05 * glm::length(seen[0].hi - seen[0].lo));
}

TEST(MotionFootprint, RaysReachOnlyWhatIsInFrontOfTheirHit) {
  // A unit cube sliding from x = -1 to 1 at depth 5 over the shutter sweeps x in [-1.5, 1.5],
  // depths [4.5, 5.5]; a static wall behind it.
  const Scene scene = testing::sceneFromJson(R"({"effects": ["motion_blur"], "shutter": {"center": 0.5, "exposure": 0.5},
    "camera": {"position": [0, 0, 0], "look_at": [0, 0, -1]},
    "objects": [{"shape": "box", "size": [1, 1, 1], "transform": {"translation": [0, 0, -5]},
                 "motion": {"linear_velocity": [4, 0, 0]}},
                {"shape": "quad", "size": [100, 100], "transform": {"translation": [0, 0, -20]}}]})");
  EmbreeDevice device;
  RayScene rays(scene, device);
  const MotionFootprint footprint(rays);
  ASSERT_EQ(footprint.boxes().size(), 1u);
  const Box& box = footprint.boxes()[0];
  EXPECT_NEAR(box.lo.x, -1.5, 1e-3);
  EXPECT_NEAR(box.hi.x, 1.5, 1e-3);
  EXPECT_NEAR(box.lo.z, -5.5, 1e-3);
  EXPECT_NEAR(box.hi.z, -4.5, 1e-3);
  const Ray axis{dvec3(0.0), dvec3(0, 0, -1)};
  const Ray edge{dvec3(0.0), glm::normalize(dvec3(1.45, 0, -5.5))};  // grazes the far corner
  const Ray aside{dvec3(0.0), glm::normalize(dvec3(0.4, 0, -1))};    // x = 1.8 at depth 4.5
  EXPECT_TRUE(footprint.reaches(axis, kInfinity));
  EXPECT_TRUE(footprint.reaches(axis, 20.0)) << "the wall is behind the motion";
  EXPECT_FALSE(footprint.reaches(axis, 4.0)) << "a static surface in front hides the motion";
  EXPECT_TRUE(footprint.reaches(edge, 20.0));
  EXPECT_FALSE(footprint.reaches(aside, kInfinity));
  const Ray up{dvec3(0.0, 0.0, -5.0), dvec3(0, 1, 0)};  // starts inside, along an axis
  EXPECT_TRUE(footprint.reaches(up, 0.1));
}

}  // namespace
}  // namespace fxt::motion_footprint_test
