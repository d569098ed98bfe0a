#include "groundtruth/motion_steps.h"

#include <gtest/gtest.h>

#include <random>

#include "groundtruth/ray_scene.h"
#include "support/scene_json.h"

namespace fxt::motion_steps_test {
namespace {

using testing::sceneFromJson;

double maxDifference(const dmat4& a, const dmat4& b) {
  double d = 0.0;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) d = std::max(d, std::abs(a[c][r] - b[c][r]));
  return d;
}

TEST(DecomposedTransform, RoundTripsRotationScaleShearAndMirror) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int i = 0; i < 200; ++i) {
    dmat4 m(1.0);
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) m[c][r] = u(rng);
    m[3] = dvec4(u(rng) * 1000, u(rng), u(rng), 1.0);
    if (std::abs(glm::determinant(glm::dmat3(m))) < 1e-3) continue;
    const auto d = DecomposedTransform::fromMatrix(m);
    EXPECT_NEAR(glm::length(d.rotation), 1.0, 1e-12);
    EXPECT_LT(maxDifference(d.matrix(), m), 1e-9);
    EXPECT_EQ(d.upper[0][1], 0.0);  // upper triangular
    EXPECT_EQ(d.upper[0][2], 0.0);
    EXPECT_EQ(d.upper[1][2], 0.0);
  }
}

std::string spinner(const std::string& motion, double exposure = 0.5) {
  return R"({"resolution": [32, 32], "effects": ["motion_blur"],
    "shutter": {"center": 0.5, "exposure": )" + std::to_string(exposure) + R"(},
    "camera": {"position": [0, 0, 10], "look_at": [0, 0, 0]},
    "objects": [{"name": "parent", "shape": "box", "size": [0.2, 0.2, 0.2], "motion": )" + motion + "}]}";
}

TEST(MotionSteps, StaticAndZeroExposureNodesGetOneStep) {
  const Scene still = sceneFromJson(spinner(R"({})"));
  EXPECT_EQ(planMotionSteps(still, still.instances[0].node, dvec3(-1), dvec3(1)).steps.size(), 1u);
  const Scene shut = sceneFromJson(spinner(R"({"linear_velocity": [1, 0, 0]})", 0.0));
  EXPECT_EQ(planMotionSteps(shut, shut.instances[0].node, dvec3(-1), dvec3(1)).steps.size(), 1u);
}

TEST(MotionSteps, SpinAboutTheOriginIsExactWithQuaternionSteps) {
  // A constant-axis spin is exactly a slerp: three steps (ends and center) follow it, even at
  // 120 degrees over the shutter, where linear matrix interpolation would shrink the box.
  const Scene scene = sceneFromJson(spinner(R"({"angular_velocity_deg": [0, 0, 240]})"));
  const auto plan = planMotionSteps(scene, scene.instances[0].node, dvec3(-1), dvec3(1));
  EXPECT_EQ(plan.steps.size(), 3u);
  EXPECT_LT(plan.maxDeviation, 1e-9);
  for (double t : {0.3, 0.41, 0.55, 0.7}) {
    EXPECT_LT(maxDifference(plan.at(t), scene.worldTransform(scene.instances[0].node, t)), 1e-9);
  }
}

TEST(MotionSteps, OrbitNeedsMoreStepsAndStaysWithinTolerance) {
  // A box 5 m off a spinning parent sweeps an arc; lerped translation would cut the chord.
  Scene scene = sceneFromJson(spinner(R"({"angular_velocity_deg": [0, 0, 45]})"));
  Node child;
  child.parent = scene.instances[0].node;
  child.track.rest.translation = {5, 0, 0};
  const int node = scene.addNode(child);
  MotionStepOptions options;
  const auto plan = planMotionSteps(scene, node, dvec3(-0.1), dvec3(0.1), options);
  EXPECT_GT(plan.steps.size(), 3u);
  const double diagonal = std::sqrt(3.0) * 0.2;
  EXPECT_LE(plan.maxDeviation, options.relativeTolerance * diagonal * 1.0001);
  // Independent check at times the planner never probed.
  for (int i = 0; i <= 50; ++i) {
    const double t = 0.2501 + 0.4998 * i / 50.0;
    const dvec3 truth(scene.worldTransform(node, t) * dvec4(0.1, 0.1, 0.1, 1));
    const dvec3 approx(plan.at(t) * dvec4(0.1, 0.1, 0.1, 1));
    EXPECT_LT(glm::length(truth - approx), 2 * options.relativeTolerance * diagonal) << t;
  }
}

TEST(RayScene, RaysAtShutterTimesHitTheMovingObjectWhereItTrulyIs) {
  // A small box on a 3 m orbit: at each sampled time a ray aimed at its true center hits it.
  Scene scene = sceneFromJson(R"({"resolution": [32, 32], "effects": ["motion_blur"],
    "shutter": {"center": 0.5, "exposure": 1.0},
    "camera": {"position": [0, 0, 10], "look_at": [0, 0, 0]},
    "objects": [{"name": "pivot", "shape": "box", "size": [0.01, 0.01, 0.01],
                 "motion": {"angular_velocity_deg": [0, 0, 270]}}]})");
  Node child;
  child.parent = scene.instances[0].node;
  child.track.rest.translation = {3, 0, 0};
  const int node = scene.addNode(child);
  scene.meshes.push_back(scene.meshes[0]);
  scene.meshes.back().positions = {{-0.05f, -0.05f, 0}, {0.05f, -0.05f, 0}, {0.05f, 0.05f, 0}, {-0.05f, 0.05f, 0}};
  scene.meshes.back().triangles = {{0, 1, 2}, {0, 2, 3}};
  scene.instances.push_back({"orbiter", 1, node});
  EmbreeDevice device;
  RayScene rays(scene, device);
  for (int i = 0; i <= 20; ++i) {
    const double t = i / 20.0;
    const dvec3 center(scene.worldTransform(node, t) * dvec4(0, 0, 0, 1));
    const dvec3 origin(center.x, center.y, 10);
    const auto hit = rays.intersect(origin, {0, 0, -1}, t);
    ASSERT_TRUE(hit.has_value()) << "t = " << t;
    EXPECT_EQ(hit->instance, 1) << "t = " << t;
  }
}

TEST(RayScene, QueriesAtTheShutterCenterMeetTheSceneFrozenThere) {
  // A spinning, sliding box: at the shutter center queries go to a static scene of the exact
  // center transforms (no motion path), elsewhere to the moving one; both place the box where
  // the center matrix puts it, and a scene with nothing moving keeps one Embree scene.
  Scene scene = sceneFromJson(R"({"resolution": [32, 32], "effects": ["ao", "motion_blur"],
    "shutter": {"center": 0.5, "exposure": 1.0},
    "camera": {"position": [0, 0, 10], "look_at": [0, 0, 0]},
    "objects": [{"name": "box", "shape": "box", "size": [1, 1, 1],
                 "motion": {"linear_velocity": [0.4, 0, 0], "angular_velocity_deg": [0, 0, 90]}}]})");
  EmbreeDevice device;
  const RayScene rays(scene, device);
  ASSERT_GT(rays.motion(0).steps.size(), 1u);
  EXPECT_TRUE(rays.hasFrozenCenter());
  EXPECT_NE(rays.handle(0.5), rays.movingHandle());
  EXPECT_EQ(rays.handle(0.25), rays.movingHandle());
  const dmat4 center = scene.worldTransform(scene.instances[0].node, 0.5);
  for (int i = 0; i < 64; ++i) {
    // Rays down the z axis at points spread over the box's top face, as placed at the center.
    const dvec3 local(-0.45 + 0.9 * (i % 8) / 7.0, -0.45 + 0.9 * (i / 8) / 7.0, 0.5);
    const dvec3 top(center * dvec4(local, 1.0));
    const dvec3 origin(top.x, top.y, 5.0);
    const auto frozen = rays.intersect(origin, {0, 0, -1}, 0.5);
    ASSERT_TRUE(frozen.has_value()) << i;
    EXPECT_NEAR(frozen->distance, 5.0 - top.z, 1e-5) << i;
    EXPECT_EQ(frozen->instance, 0);
    // The moving scene at (nearly) the same time agrees to its motion steps' tolerance.
    const auto moving = rays.intersect(origin, {0, 0, -1}, 0.5 + 1e-9);
    ASSERT_TRUE(moving.has_value()) << i;
    EXPECT_NEAR(moving->distance, frozen->distance, 1e-3) << i;
    EXPECT_TRUE(rays.occluded(origin, {0, 0, -1}, 0.5, 0.0f, 10.0f));
  }

  Scene still = scene;
  still.shutter.exposure = 0.0;
  const RayScene stillRays(still, device);
  EXPECT_FALSE(stillRays.hasFrozenCenter());
  EXPECT_EQ(stillRays.handle(0.5), stillRays.movingHandle());
}

}  // namespace
}  // namespace fxt::motion_steps_test
