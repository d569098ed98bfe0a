// Motion-blur ground truth as a job: the sharp-frame short cut for scenes without motion, the
// cache and its keys, and the sharp frame handed out with it.
#include "groundtruth/mb_truth.h"

#include <gtest/gtest.h>

#include <cstring>
#include <functional>

#include "scenes/scene_library.h"
#include "support/temp_dir.h"

namespace fxt::mb_truth_test {
namespace {

bool sameBits(std::span<const float> a, std::span<const float> b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size_bytes()) == 0;
}

void expectSharpFrame(const MbTruth& truth) {
  EXPECT_TRUE(truth.sharpFrame);
  EXPECT_EQ(truth.stats.rays, 0u);
  for (int c = 0; c < 3; ++c) {
    EXPECT_TRUE(sameBits(truth.blurred.channel(mbchannel::kColor[c]), truth.sharp.channel(gbuffer::kColor[c])))
        << mbchannel::kColor[c];
  }
  for (float v : truth.blurred.channel(mbchannel::kStderr)) ASSERT_EQ(v, 0.0f);
  for (float v : truth.blurred.channel(mbchannel::kSamples)) ASSERT_EQ(v, 1.0f);
}

TEST(MbTruth, SceneWithoutMotionIsTheSharpFrameAndNeverCached) {
  testing::TempDir dir;
  GroundTruthCache cache(dir / "cache");
  Scene scene = loadScene("floor-wall");
  scene.resolution = {32, 18};
  ASSERT_TRUE(mbTruthIsSharpFrame(scene));
  EmbreeDevice device;
  RayScene rays(scene, device);
  const MbTruth truth = computeMbTruth(rays, MbSettings{}, &cache);
  expectSharpFrame(truth);
  EXPECT_FALSE(truth.fromCache);
  EXPECT_EQ(truth.blurred.metadata().at("mb.source"), "sharp frame (no motion over the shutter)");
  EXPECT_TRUE(std::filesystem::is_empty(cache.folder())) << "nothing worth storing";
}

TEST(MbTruth, ZeroExposureIsTheSharpFrameEvenWhenThingsMove) {
  Scene moving = loadScene("cornell-box");
  moving.resolution = {32, 18};
  ASSERT_FALSE(mbTruthIsSharpFrame(moving));
  MbSettings s;
  s.exposure = 0.0;
  const Scene scene = withMbShutter(moving, s);
  EXPECT_TRUE(mbTruthIsSharpFrame(scene));
  EmbreeDevice device;
  RayScene rays(scene, device);
  const MbTruth truth = computeMbTruth(rays, s, nullptr);
  expectSharpFrame(truth);
  for (float v : truth.sharp.channel(gbuffer::kVelocity[0])) ASSERT_EQ(v, 0.0f);
}

TEST(MbTruth, SecondRunComesFromTheCacheWithTheSameBits) {
  testing::TempDir dir;
  GroundTruthCache cache(dir / "cache");
  Scene scene = loadScene("cornell-box");
  scene.resolution = {24, 16};
  EmbreeDevice device;
  RayScene rays(scene, device);
  MbSettings s;
  s.maxSamples = 256;
  const MbTruth first = computeMbTruth(rays, s, &cache);
  EXPECT_FALSE(first.fromCache);
  EXPECT_FALSE(first.sharpFrame);
  EXPECT_GT(first.stats.rays, 0u);
  EXPECT_TRUE(cache.contains(mbTruthKey(scene, s)));
  const MbTruth second = computeMbTruth(rays, s, &cache);
  EXPECT_TRUE(second.fromCache);
  EXPECT_EQ(second.stats.rays, 0u);
  for (const auto& c : first.blurred.channelNames()) {
    EXPECT_TRUE(sameBits(first.blurred.channel(c), second.blurred.channel(c))) << c;
  }
  EXPECT_EQ(second.blurred.metadata().at("kind"), "mb");
  // The sharp frame is rendered on every run, on the same shutter.
  EXPECT_TRUE(sameBits(first.sharp.channel(gbuffer::kVelocity[0]), second.sharp.channel(gbuffer::kVelocity[0])));
}

TEST(MbTruth, KeysChangeWithEverythingThatChangesTheNumbers) {
  const Scene scene = loadScene("cornell-box");
  const MbSettings s;
  const std::string base = mbTruthKey(scene, s);
  EXPECT_EQ(base, mbTruthKey(loadScene("cornell-box"), s));
  MbSettings longer = s;
  longer.exposure = 0.75;
  EXPECT_NE(base, mbTruthKey(withMbShutter(scene, longer), longer)) << "the exposure changes the shutter";
  MbSettings same = s;
  same.exposure = scene.shutter.exposure;
  EXPECT_EQ(base, mbTruthKey(withMbShutter(scene, same), same)) << "an override equal to the scene's";
  for (auto change : std::vector<std::function<void(MbSettings&)>>{
           [](MbSettings& t) { t.seed = 1; }, [](MbSettings& t) { t.sampler = AoSampler::Random; },
           [](MbSettings& t) { t.replicates = 8; }, [](MbSettings& t) { t.minSamples = 128; },
           [](MbSettings& t) { t.maxSamples = 2048; }, [](MbSettings& t) { t.targetStderr = 0.01; }}) {
    MbSettings t = s;
    change(t);
    EXPECT_NE(base, mbTruthKey(scene, t));
  }
  Scene bigger = scene;
  bigger.resolution.x += 1;
  EXPECT_NE(base, mbTruthKey(bigger, s));
  Scene faster = scene;
  faster.nodes.back().track.linearVelocity.x += 1e-9;
  EXPECT_NE(base, mbTruthKey(faster, s));
}

}  // namespace
}  // namespace fxt::mb_truth_test
