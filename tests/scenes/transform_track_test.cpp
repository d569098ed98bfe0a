#include "scenes/transform_track.h"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <vector>

#include "scenes/node_origin.h"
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

TEST(TransformTrack, OrientationStaticWithinLetsOnlyTheTranslationMove) {
  TransformTrack track;
  track.linearVelocity = {0.3, 0, 0};
  track.translationKeys.times = {0.0, 1.0};
  track.translationKeys.values = {{0, 0, 0}, {1, 2, 3}};
  EXPECT_FALSE(track.isStaticWithin(0.25, 0.75));
  EXPECT_TRUE(track.orientationStaticWithin(0.25, 0.75));
  track.rotationKeys.times = {0.0, 1.0};
  track.rotationKeys.values = {dquat(1, 0, 0, 0), glm::angleAxis(0.5, dvec3(0, 1, 0))};
  EXPECT_FALSE(track.orientationStaticWithin(0.25, 0.75));  // turns
  EXPECT_TRUE(track.orientationStaticWithin(1.0, 2.0));     // after the last key
  track.rotationKeys = {};
  track.scaleKeys.times = {0.0, 0.2, 0.8, 1.0};
  track.scaleKeys.values = {dvec3(1.0), dvec3(2.0), dvec3(2.0), dvec3(1.0)};
  EXPECT_TRUE(track.orientationStaticWithin(0.3, 0.7));   // between two equal keys
  EXPECT_FALSE(track.orientationStaticWithin(0.1, 0.7));  // crosses a ramp
  track.scaleKeys = {};
  track.angularVelocity = {0, 1e-9, 0};
  EXPECT_FALSE(track.orientationStaticWithin(0.25, 0.75));
  EXPECT_TRUE(track.orientationStaticWithin(0.5, 0.5));  // a closed shutter sees one pose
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

// Root turned and scaled, a middle node on translation keys, a leaf turned at rest and
// translating by velocity: the chain of a camera on a dolly under a rotated rig.
Scene translatingChain() {
  Scene scene;
  Node root;
  root.track.rest.rotation = glm::angleAxis(0.7, glm::normalize(dvec3(1, 2, -0.5)));
  root.track.rest.scale = {1.5, 0.75, 2.0};
  root.track.rest.translation = {-3.25, 0.5, 4096.0};
  const int r = scene.addNode(root);
  Node middle;
  middle.parent = r;
  middle.track.translationKeys.times = {0.0, 0.4, 1.0};
  middle.track.translationKeys.values = {{0, 0, 0}, {0.3, -0.1, 2.0}, {-1.0, 0.25, 0.5}};
  const int m = scene.addNode(middle);
  Node leaf;
  leaf.parent = m;
  leaf.track.rest.rotation = glm::angleAxis(-1.1, glm::normalize(dvec3(0.2, 1, 0.3)));
  leaf.track.rest.translation = {0.1, 1.7, -0.3};
  leaf.track.linearVelocity = {0.15, 0.02, -0.3};
  scene.addNode(leaf);
  return scene;
}

TEST(Scene, OnlyTranslatesWithinWalksTheWholeChain) {
  Scene scene = translatingChain();
  EXPECT_FALSE(scene.nodeStaticWithin(2, 0.25, 0.75));
  EXPECT_TRUE(scene.nodeOnlyTranslatesWithin(2, 0.25, 0.75));
  scene.nodes[0].track.angularVelocity = {0, 0.1, 0};  // the rig turns: so does the leaf
  EXPECT_FALSE(scene.nodeOnlyTranslatesWithin(2, 0.25, 0.75));
  EXPECT_TRUE(scene.nodeOnlyTranslatesWithin(2, 0.5, 0.5));
}

// The same bits, not merely equal values: -0.0 and 0.0 count as different.
bool sameBits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

TEST(TransformTrack, TranslationAtIsEvaluatesTranslationBitForBit) {
  TransformTrack keyed;
  keyed.translationKeys.times = {0.1, 0.4, 0.9};
  keyed.translationKeys.values = {{-0.0, 1, 2}, {0.3, -0.0, 2.0}, {-1.0, 0.25, -0.0}};
  TransformTrack drifting;
  drifting.rest.translation = {-0.0, 7.5, -2.0};
  drifting.linearVelocity = {0.0, -0.3, 1e-9};
  TransformTrack both = keyed;
  both.linearVelocity = {0.25, 0.0, -0.5};
  both.rotationKeys.times = {0.0, 1.0};
  both.rotationKeys.values = {dquat(1, 0, 0, 0), glm::angleAxis(0.5, dvec3(0, 1, 0))};
  for (const TransformTrack* track : {&keyed, &drifting, &both}) {
    for (int i = -8; i <= 72; ++i) {
      const double t = i / 64.0;
      const dvec3 a = track->translationAt(t), b = track->evaluate(t).translation;
      for (int c = 0; c < 3; ++c) ASSERT_TRUE(sameBits(a[c], b[c])) << "t " << t << ": " << a[c] << " vs " << b[c];
    }
  }
}

TEST(TransformTrack, LinearPartConstantOnlyWhereNoKeyOrSpinCanMoveIt) {
  TransformTrack track;
  track.rest.rotation = glm::angleAxis(0.3, dvec3(1, 0, 0));
  track.translationKeys.times = {0.0, 1.0};
  track.translationKeys.values = {{0, 0, 0}, {1, 2, 3}};
  track.linearVelocity = {1, 0, 0};
  EXPECT_TRUE(track.linearPartConstant()) << "translation alone moves";
  track.rotationKeys.times = {0.5};
  track.rotationKeys.values = {glm::angleAxis(0.2, dvec3(0, 0, 1))};
  EXPECT_TRUE(track.linearPartConstant()) << "one key holds for all time";
  track.rotationKeys.times = {0.0, 1.0};
  track.rotationKeys.values = {dquat(1, 0, 0, 0), dquat(1, 0, 0, 0)};
  EXPECT_FALSE(track.linearPartConstant()) << "a slerp between equal keys need not give their bits";
  track.rotationKeys = {};
  track.scaleKeys.times = {0.0, 1.0};
  track.scaleKeys.values = {dvec3(1.0), dvec3(2.0)};
  EXPECT_FALSE(track.linearPartConstant());
  track.scaleKeys = {};
  track.angularVelocity = {0, 0.1, 0};
  EXPECT_FALSE(track.linearPartConstant());
}

TEST(NodeOrigin, IsTheWorldTransformsOriginBitForBit) {
  // translatingChain, then with a root that turns on keys (evaluated whole at every t) and a
  // middle that holds a -0.0 under a zero velocity (its sign follows t - referenceTime).
  Scene scene = translatingChain();
  std::vector<Scene> scenes{scene};
  scene.nodes[0].track.rotationKeys.times = {0.0, 1.0};
  scene.nodes[0].track.rotationKeys.values = {scene.nodes[0].track.rest.rotation, dquat(1, 0, 0, 0)};
  scene.nodes[1].track.translationKeys = {};
  scene.nodes[1].track.rest.translation = {-0.0, 0.5, -0.0};
  scene.nodes[1].track.linearVelocity = {0.0, 0.0, 0.0};
  scenes.push_back(scene);
  for (const Scene& s : scenes) {
    for (int node = 0; node < 3; ++node) {
      const NodeOrigin origin(s, node);
      for (int i = -4; i <= 68; ++i) {
        for (const double t : {i / 64.0 + 1e-3 * i, i / 64.0 + 1e-3 * i * i}) {
          const dvec3 a = origin.at(t), b(s.worldTransform(node, t)[3]);
          for (int c = 0; c < 3; ++c) ASSERT_TRUE(sameBits(a[c], b[c])) << "node " << node << ", t " << t;
        }
      }
    }
  }
}

}  // namespace
}  // namespace fxt::transform_track_test
