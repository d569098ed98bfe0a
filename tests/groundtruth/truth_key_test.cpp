// The ground-truth cache keys see every input that changes a number: each field of the AO and
// motion-blur settings, the radius index, the reference kind and each part of the scene's
// content, perturbed one at a time. The settings are taken apart with structured bindings, so
// a field added to AoSettings or MbSettings stops this file compiling until it is keyed and
// tested here. And each radius of a multi-radius trace goes through the cache as its own image.
#include <gtest/gtest.h>

#include <functional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "groundtruth/ao_truth.h"
#include "groundtruth/embree_device.h"
#include "groundtruth/gt_cache.h"
#include "groundtruth/mb_truth.h"
#include "scenes/scene_hash.h"
#include "scenes/scene_library.h"
#include "support/temp_dir.h"

namespace fxt::truth_key_test {
namespace {

using SceneChange = std::pair<const char*, std::function<void(Scene&)>>;

// Every part of a scene the trace reads, changed by a little. Names, descriptions, notes, the
// source path and the effect requests change no pixel and are not keyed.
std::vector<SceneChange> sceneChanges() {
  return {
      {"resolution", [](Scene& s) { s.resolution.y += 1; }},
      {"frames per second", [](Scene& s) { s.framesPerSecond *= 1.5; }},
      {"field of view", [](Scene& s) { s.camera.fovYDegrees += 1e-9; }},
      {"near plane", [](Scene& s) { s.camera.nearPlane *= 2.0; }},
      {"far plane", [](Scene& s) { s.camera.farPlane *= 2.0; }},
      {"camera node", [](Scene& s) { s.camera.node = s.camera.node == 0 ? 1 : 0; }},
      {"shutter center", [](Scene& s) { s.shutter.center += 0.125; }},
      {"shutter exposure", [](Scene& s) { s.shutter.exposure *= 0.5; }},
      {"ambient", [](Scene& s) { s.lighting.ambient *= 0.5; }},
      {"light direction", [](Scene& s) { s.lighting.toLight = glm::normalize(s.lighting.toLight + dvec3(0.1, 0.0, 0.0)); }},
      {"light strength", [](Scene& s) { s.lighting.strength += 0.25; }},
      {"background", [](Scene& s) { s.background.g += 0.125f; }},
      {"node parent", [](Scene& s) { s.nodes.back().parent = s.nodes.back().parent == 0 ? -1 : 0; }},
      {"rest translation", [](Scene& s) { s.nodes.back().track.rest.translation.x += 1e-6; }},
      {"rest rotation", [](Scene& s) { s.nodes.back().track.rest.rotation = glm::angleAxis(0.01, dvec3(0, 1, 0)) * s.nodes.back().track.rest.rotation; }},
      {"rest scale", [](Scene& s) { s.nodes.back().track.rest.scale.z *= 1.01; }},
      {"reference time", [](Scene& s) { s.nodes.back().track.referenceTime += 0.25; }},
      {"linear velocity", [](Scene& s) { s.nodes.back().track.linearVelocity.y += 1e-9; }},
      {"angular velocity", [](Scene& s) { s.nodes.back().track.angularVelocity.x += 1e-9; }},
      {"translation key", [](Scene& s) {
         auto& k = s.nodes.back().track.translationKeys;
         k.times = {0.0, 1.0};
         k.values = {dvec3(0.0), dvec3(0.0, 0.0, 0.1)};
       }},
      {"rotation key", [](Scene& s) {
         auto& k = s.nodes.back().track.rotationKeys;
         k.times = {0.0, 1.0};
         k.values = {dquat(1, 0, 0, 0), glm::angleAxis(0.1, dvec3(0, 1, 0))};
       }},
      {"scale key", [](Scene& s) {
         auto& k = s.nodes.back().track.scaleKeys;
         k.times = {0.0, 1.0};
         k.values = {dvec3(1.0), dvec3(1.1)};
       }},
      {"vertex", [](Scene& s) { s.meshes[0].positions[0].y += 1e-6f; }},
      {"uv", [](Scene& s) {
         auto& m = s.meshes[0];
         m.uvs.assign(m.positions.size(), vec2(0.25f));
       }},
      {"triangle", [](Scene& s) { std::swap(s.meshes[0].triangles[0].x, s.meshes[0].triangles[0].y); }},
      {"mesh material", [](Scene& s) { s.meshes[0].material = s.meshes[0].material == 0 ? 1 : 0; }},
      {"base color", [](Scene& s) { s.materials[0].baseColorFactor.r *= 0.5f; }},
      {"base color texture", [](Scene& s) {
         s.textures.push_back({"t", 1, 1, {vec4(0.5f)}});
         s.materials[0].baseColorTexture = static_cast<int>(s.textures.size()) - 1;
       }},
      {"instance mesh", [](Scene& s) { s.instances[0].mesh = s.instances[0].mesh == 0 ? 1 : 0; }},
      {"instance node", [](Scene& s) { s.instances[0].node = s.instances[0].node == 0 ? 1 : 0; }},
  };
}

Scene movingScene() {
  Scene s = loadScene("cornell-box");
  EXPECT_TRUE(s.hasMotion()) << "the test wants a scene whose truth is integrated";
  EXPECT_GE(s.meshes.size(), 2u);
  EXPECT_GE(s.materials.size(), 2u);
  EXPECT_GE(s.nodes.size(), 2u);
  return s;
}

TEST(TruthKeys, EveryAoSettingAndTheRadiusIndexAndTheReferenceChangeTheKey) {
  const Scene scene = movingScene();
  const AoSettings base;
  std::vector<std::pair<std::string, AoSettings>> variants;
  auto vary = [&](const char* what, auto&& change) {
    AoSettings t = base;
    // Adding a field to AoSettings breaks this binding: key it in aoTruthKey and vary it here.
    auto& [radii, weighting, sampler, replicates, minSamples, maxSamples, targetStderr, seed] = t;
    change(radii, weighting, sampler, replicates, minSamples, maxSamples, targetStderr, seed);
    variants.emplace_back(what, t);
  };
  vary("a radius", [](auto& radii, auto&...) { radii[0] *= 2.0; });
  vary("another radius", [](auto& radii, auto&...) { radii.push_back(1.0); });
  vary("uniform", [](auto&, auto& w, auto&...) { w = AoWeighting::Uniform; });
  vary("obscurance", [](auto&, auto& w, auto&...) { w = AoWeighting::Obscurance; });
  vary("sampler", [](auto&, auto&, auto& sampler, auto&...) { sampler = AoSampler::Random; });
  vary("replicates", [](auto&, auto&, auto&, auto& k, auto&...) { k = 8; });
  vary("min samples", [](auto&, auto&, auto&, auto&, auto& n, auto&...) { n = 128; });
  vary("max samples", [](auto&, auto&, auto&, auto&, auto&, auto& n, auto&...) { n = 2048; });
  vary("target stderr", [](auto&, auto&, auto&, auto&, auto&, auto&, auto& t, auto&) { t = 0.0025; });
  vary("seed", [](auto&, auto&, auto&, auto&, auto&, auto&, auto&, auto& seed) { seed = 7u; });

  std::set<std::string> keys;
  const std::string key = aoTruthKey(scene, base, 0, AoReference::RayTraced);
  keys.insert(key);
  EXPECT_EQ(key, aoTruthKey(movingScene(), base, 0, AoReference::RayTraced)) << "the same inputs, the same key";
  for (const auto& [what, t] : variants) {
    EXPECT_TRUE(keys.insert(aoTruthKey(scene, t, 0, AoReference::RayTraced)).second) << what;
  }
  AoSettings two = base;
  two.radii = {0.25, 1.0};
  EXPECT_TRUE(keys.insert(aoTruthKey(scene, two, 1, AoReference::RayTraced)).second) << "radius index 1";
  EXPECT_TRUE(keys.insert(aoTruthKey(scene, two, 0, AoReference::RayTraced)).second) << "radius index 0";
  EXPECT_TRUE(keys.insert(aoTruthKey(scene, base, 0, AoReference::HeightField)).second) << "height field";
}

TEST(TruthKeys, EveryMbSettingChangesTheKey) {
  const Scene scene = movingScene();
  const MbSettings base;
  std::vector<std::pair<std::string, MbSettings>> variants;
  auto vary = [&](const char* what, auto&& change) {
    MbSettings t = base;
    // Adding a field to MbSettings breaks this binding: key it in mbTruthKey and vary it here.
    auto& [exposure, sampler, replicates, minSamples, maxSamples, targetStderr, seed] = t;
    change(exposure, sampler, replicates, minSamples, maxSamples, targetStderr, seed);
    variants.emplace_back(what, t);
  };
  vary("exposure", [](auto& e, auto&...) { e = 0.25; });
  vary("sampler", [](auto&, auto& sampler, auto&...) { sampler = AoSampler::Random; });
  vary("replicates", [](auto&, auto&, auto& k, auto&...) { k = 8; });
  vary("min samples", [](auto&, auto&, auto&, auto& n, auto&...) { n = 128; });
  vary("max samples", [](auto&, auto&, auto&, auto&, auto& n, auto&...) { n = 2048; });
  vary("target stderr", [](auto&, auto&, auto&, auto&, auto&, auto& t, auto&) { t = 0.0025; });
  vary("seed", [](auto&, auto&, auto&, auto&, auto&, auto&, auto& seed) { seed = 7u; });

  std::set<std::string> keys;
  keys.insert(mbTruthKey(withMbShutter(scene, base), base));
  for (const auto& [what, t] : variants) {
    // The exposure reaches the key through the shutter it sets (withMbShutter), as every caller applies it.
    EXPECT_TRUE(keys.insert(mbTruthKey(withMbShutter(scene, t), t)).second) << what;
  }
}

TEST(TruthKeys, EveryPartOfTheSceneChangesBothKeys) {
  const Scene base = movingScene();
  const AoSettings ao;
  const MbSettings mb;
  std::set<std::string> aoKeys{aoTruthKey(base, ao, 0, AoReference::RayTraced)};
  std::set<std::string> mbKeys{mbTruthKey(base, mb)};
  for (const auto& [what, change] : sceneChanges()) {
    Scene s = base;
    change(s);
    EXPECT_TRUE(aoKeys.insert(aoTruthKey(s, ao, 0, AoReference::RayTraced)).second) << what;
    EXPECT_TRUE(mbKeys.insert(mbTruthKey(s, mb)).second) << what;
  }
  // What no pixel depends on leaves the keys alone.
  Scene renamed = base;
  renamed.name = "another-name";
  renamed.description = "another description";
  renamed.notes.push_back("a note");
  EXPECT_EQ(aoTruthKey(renamed, ao, 0, AoReference::RayTraced), aoTruthKey(base, ao, 0, AoReference::RayTraced));
  EXPECT_EQ(mbTruthKey(renamed, mb), mbTruthKey(base, mb));
}

TEST(TruthKeys, EachRadiusGoesThroughTheCacheAsItsOwnImage) {
  testing::TempDir dir;
  Scene scene = loadScene("floor-wall");
  scene.resolution = {16, 9};
  EmbreeDevice device;
  RayScene rays(scene, device);
  EXPECT_EQ(rays.contentHash(), sceneContentHash(scene)) << "the truths key on the hash the RayScene keeps";
  AoSettings s;
  s.radii = {0.25, 1.0, 4.0};
  s.maxSamples = 64;
  s.targetStderr = 0.0;
  const GroundTruthCache cache(dir.path() / "cache");
  const AoTruth computed = computeAoTruth(rays, s, AoReference::RayTraced, &cache);
  ASSERT_FALSE(computed.fromCache);
  ASSERT_EQ(computed.result.images.size(), 3u);
  const AoTruth loaded = computeAoTruth(rays, s, AoReference::RayTraced, &cache);
  ASSERT_TRUE(loaded.fromCache);
  ASSERT_EQ(loaded.result.images.size(), 3u);
  for (std::size_t j = 0; j < 3; ++j) {
    SCOPED_TRACE("radius " + std::to_string(s.radii[j]));
    for (const auto& name : computed.result.images[j].channelNames()) {
      auto a = computed.result.images[j].channel(name);
      auto b = loaded.result.images[j].channel(name);
      ASSERT_EQ(a.size(), b.size());
      EXPECT_EQ(0, std::memcmp(a.data(), b.data(), a.size_bytes())) << name;
    }
  }
  // The radii see different occlusion next to the wall: a shared key would show as equal images.
  auto v0 = loaded.result.images[0].channel("ao.V");
  auto v2 = loaded.result.images[2].channel("ao.V");
  double differ = 0.0;
  for (std::size_t i = 0; i < v0.size(); ++i) {
    if (std::isfinite(v0[i])) differ = std::max(differ, std::abs(double(v0[i]) - double(v2[i])));
  }
  EXPECT_GT(differ, 0.05);
  // One entry per radius.
  std::set<std::string> keys;
  for (std::size_t j = 0; j < 3; ++j) {
    const std::string key = aoTruthKey(scene, s, j, AoReference::RayTraced);
    EXPECT_TRUE(cache.contains(key));
    keys.insert(key);
  }
  EXPECT_EQ(keys.size(), 3u);
}

}  // namespace
}  // namespace fxt::truth_key_test
