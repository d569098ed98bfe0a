#include "scenes/transform_track.h"

#include <gtest/gtest.h>

#include "scenes/scene.h"

namespace fxt::transform_track_test {
namespace {

void expectNear(const dvec3& a, const dvec3& b, double tol = 1e-12) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

dvec3 apply(const dmat4& m, const dvec3& p) { return dvec3(m * dvec4(p, 1.0)); }

TEST(TransformTrack, LinearVelocityIsZeroAtReferenceTime) {
  TransformTrack track;
  track.rest.translation = {1, 2, 3};
  track.linearVelocity = {0.5, 0, -1};
  track.referenceTime = 0.5;
  expectNear(track.evaluate(0.5).translation, {1, 2, 3});
  expectNear(track.evaluate(1.0).translation, {1.25, 2, 2.5});
  expectNear(track.evaluate(0.0).translation, {0.75, 2, 3.5});
}

TEST(TransformTrack, AngularVelocityRotatesAboutTheNodeOrigin) {
  TransformTrack track;
  track.referenceTime = 0.0;
  track.angularVelocity = {0, kPi / 2, 0};  // a quarter turn about +y per frame
  const dmat4 m = track.evaluate(1.0).matrix();
  expectNear(apply(m, {1, 0, 0}), {0, 0, -1});  // +x turns to -z under a +y rotation
  expectNear(apply(track.evaluate(2.0).matrix(), {1, 0, 0}), {-1, 0, 0});
}

TEST(TransformTrack, StaticWithinKnowsKeysAndVelocities) {
  TransformTrack track;
  EXPECT_TRUE(track.isStaticWithin(0.25, 0.75));
  track.translationKeys.times = {0.0, 0.2, 0.8, 1.0};
  track.translationKeys.values = {{0, 0, 0}, {1, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  EXPECT_TRUE(track.isStaticWithin(0.3, 0.7));   // between two equal keys
  EXPECT_FALSE(track.isStaticWithin(0.1, 0.7));  // crosses the ramp
  EXPECT_FALSE(track.isStaticWithin(0.7, 0.9));
  track.translationKeys.interpolation = Interpolation::Step;
  EXPECT_TRUE(track.isStaticWithin(0.3, 0.9));  // the key at 0.8 repeats the held value
  EXPECT_FALSE(track.isStaticWithin(0.3, 1.0));  // the step to (2,0,0) lands at 1.0
}

TEST(Keyframes, StepHoldsAndLinearBlendsAndEndsClamp) {
  Keyframes<dvec3> keys;
  keys.times = {1.0, 2.0};
  keys.values = {{0, 0, 0}, {10, 0, 0}};
  expectNear(keys.evaluate(0.0), {0, 0, 0});
  expectNear(keys.evaluate(1.25), {2.5, 0, 0});
  expectNear(keys.evaluate(3.0), {10, 0, 0});
  keys.interpolation = Interpolation::Step;
  expectNear(keys.evaluate(1.99), {0, 0, 0});
  expectNear(keys.evaluate(2.0), {10, 0, 0});
}

TEST(Keyframes, RotationTakesTheShorterArc) {
  Keyframes<dquat> keys;
  keys.times = {0.0, 1.0};
  const dquat a = glm::angleAxis(0.0, dvec3(0, 1, 0));
  // -q of a +90 degree turn: the same rotation; slerp must not go the long way round.
  const dquat b = -glm::angleAxis(kPi / 2, dvec3(0, 1, 0));
  keys.values = {a, b};
  const dquat mid = keys.evaluate(0.5);
  const dvec3 p = glm::mat3_cast(mid) * dvec3(1, 0, 0);
  expectNear(p, {std::cos(kPi / 4), 0, -std::sin(kPi / 4)}, 1e-12);
}

TEST(Scene, WorldTransformAppliesParentsFirst) {
  Scene scene;
  Node parent;
  parent.track.rest.translation = {10, 0, 0};
  const int p = scene.addNode(parent);
  Node child;
  child.parent = p;
  child.track.rest.rotation = glm::angleAxis(kPi / 2, dvec3(0, 0, 1));
  const int c = scene.addNode(child);
  expectNear(apply(scene.worldTransform(c, 0.5), {1, 0, 0}), {10, 1, 0});
}

}  // namespace
}  // namespace fxt::transform_track_test
