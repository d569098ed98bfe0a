#include "groundtruth/gt_cache.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/image_io.h"
#include "groundtruth/ao_truth.h"
#include "scenes/scene_library.h"
#include "support/temp_dir.h"

namespace fxt::gt_cache_test {
namespace {

Image sample() {
  Image image(8, 4);
  auto v = image.addChannel("ao.V");
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = 0.1f * static_cast<float>(i);
  image.addChannel("ao.stderr", 0.01f);
  return image;
}

TEST(GroundTruthCache, StoresAndLoadsByKey) {
  testing::TempDir dir;
  GroundTruthCache cache(dir / "cache");
  EXPECT_FALSE(cache.load("00ff").has_value());
  cache.store("00ff", sample());
  ASSERT_TRUE(cache.contains("00ff"));
  const auto back = cache.load("00ff");
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->at("ao.V", 3, 2), sample().at("ao.V", 3, 2));
}

TEST(GroundTruthCache, TruncatedOrForeignEntriesAreMissesAndRemoved) {
  testing::TempDir dir;
  GroundTruthCache cache(dir / "cache");
  cache.store("aa11", sample());
  const auto path = cache.pathFor("aa11");
  std::filesystem::resize_file(path, std::filesystem::file_size(path) / 2);
  EXPECT_FALSE(cache.load("aa11").has_value());
  EXPECT_FALSE(std::filesystem::exists(path));

  // A valid EXR under the wrong key (a copied file) is not trusted either.
  cache.store("bb22", sample());
  std::filesystem::create_directories(cache.pathFor("cc33").parent_path());
  std::filesystem::copy_file(cache.pathFor("bb22"), cache.pathFor("cc33"));
  EXPECT_FALSE(cache.load("cc33").has_value());
  EXPECT_TRUE(cache.load("bb22").has_value());
}

TEST(GroundTruthCache, PixelsThatDoNotMatchTheirChecksumAreMisses) {
  testing::TempDir dir;
  GroundTruthCache cache(dir / "cache");
  Image image = sample();
  image.metadata()[GroundTruthCache::kFormatField] = GroundTruthCache::kEntryFormat;
  image.metadata()[GroundTruthCache::kKeyField] = "dd44";
  image.metadata()[GroundTruthCache::kChecksumField] = GroundTruthCache::entryChecksum(image);
  image.channel("ao.V")[5] += 1.0f;  // damaged after the checksum was taken
  std::filesystem::create_directories(cache.pathFor("dd44").parent_path());
  writeExr(image, cache.pathFor("dd44"));
  EXPECT_FALSE(cache.load("dd44").has_value());
}

// contains() answers what load() would: --dry-run must not call a damaged entry "cached".
TEST(GroundTruthCache, ContainsVerifiesTheEntryLikeLoad) {
  testing::TempDir dir;
  GroundTruthCache cache(dir / "cache");
  EXPECT_FALSE(cache.contains("ee55"));
  cache.store("ee55", sample());
  EXPECT_TRUE(cache.contains("ee55"));

  std::filesystem::resize_file(cache.pathFor("ee55"), std::filesystem::file_size(cache.pathFor("ee55")) - 10);
  EXPECT_FALSE(cache.contains("ee55"));
  EXPECT_TRUE(std::filesystem::exists(cache.pathFor("ee55"))) << "contains() only reports";
  EXPECT_FALSE(cache.load("ee55").has_value());
  EXPECT_FALSE(std::filesystem::exists(cache.pathFor("ee55"))) << "load() removes";

  // A whole, readable EXR whose header was edited after the checksum (here: a radius).
  cache.store("ff66", sample());
  Image edited = readExr(cache.pathFor("ff66"));
  edited.metadata()["ao.radius"] = "2";
  writeExr(edited, cache.pathFor("ff66"));
  EXPECT_FALSE(cache.contains("ff66"));
  EXPECT_FALSE(cache.load("ff66").has_value());

  // An entry of another key, copied in place, is never returned for this one.
  cache.store("aa77", sample());
  std::filesystem::create_directories(cache.pathFor("bb88").parent_path());
  std::filesystem::copy_file(cache.pathFor("aa77"), cache.pathFor("bb88"));
  EXPECT_FALSE(cache.contains("bb88"));
  EXPECT_TRUE(cache.contains("aa77"));

  // An entry without the format field (written by an older fxtruth) is recomputed too.
  Image old = sample();
  old.metadata()[GroundTruthCache::kKeyField] = "cc99";
  old.metadata()[GroundTruthCache::kChecksumField] = GroundTruthCache::entryChecksum(old);
  std::filesystem::create_directories(cache.pathFor("cc99").parent_path());
  writeExr(old, cache.pathFor("cc99"));
  EXPECT_FALSE(cache.contains("cc99"));
}

TEST(AoTruth, SecondRunComesFromTheCacheAndDamageIsRecomputed) {
  testing::TempDir dir;
  GroundTruthCache cache(dir / "cache");
  Scene scene = loadScene("cornell-box");
  scene.resolution = {24, 16};
  EmbreeDevice device;
  RayScene rays(scene, device);
  AoSettings s;
  s.radii = {0.3, 1.0};
  s.maxSamples = 128;
  const AoTruth first = computeAoTruth(rays, s, AoReference::RayTraced, &cache);
  EXPECT_FALSE(first.fromCache);
  EXPECT_GT(first.result.stats.rays, 0u);
  const AoTruth second = computeAoTruth(rays, s, AoReference::RayTraced, &cache);
  EXPECT_TRUE(second.fromCache);
  auto a = first.result.images[1].channel("ao.V");
  auto b = second.result.images[1].channel("ao.V");
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!std::isnan(a[i])) {
      EXPECT_EQ(a[i], b[i]);
    }
  }
  // Damage one radius's entry: the job is recomputed, to the same bits.
  const auto path = cache.pathFor(aoTruthKey(scene, s, 1, AoReference::RayTraced));
  std::filesystem::resize_file(path, 100);
  const AoTruth third = computeAoTruth(rays, s, AoReference::RayTraced, &cache);
  EXPECT_FALSE(third.fromCache);
  auto c = third.result.images[1].channel("ao.V");
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!std::isnan(a[i])) {
      EXPECT_EQ(a[i], c[i]);
    }
  }
}

TEST(AoTruth, KeysChangeWithEverythingThatChangesTheNumbers) {
  Scene scene = loadScene("cornell-box");
  AoSettings s;
  const std::string base = aoTruthKey(scene, s, 0, AoReference::RayTraced);
  EXPECT_EQ(base, aoTruthKey(loadScene("cornell-box"), s, 0, AoReference::RayTraced));
  EXPECT_NE(base, aoTruthKey(scene, s, 0, AoReference::HeightField));
  AoSettings t = s;
  t.seed = 1;
  EXPECT_NE(base, aoTruthKey(scene, t, 0, AoReference::RayTraced));
  t = s;
  t.radii = {0.5, 1.0};
  EXPECT_NE(base, aoTruthKey(scene, t, 0, AoReference::RayTraced));
  Scene moved = scene;
  moved.meshes[0].positions[0].x += 1e-6f;
  EXPECT_NE(base, aoTruthKey(moved, s, 0, AoReference::RayTraced));
  Scene bigger = scene;
  bigger.resolution.x += 1;
  EXPECT_NE(base, aoTruthKey(bigger, s, 0, AoReference::RayTraced));
}

TEST(HeightFieldAo, AgreesWithTheTruthWhereTheScreenSeesTheOccluder) {
  Scene scene = loadScene("floor-wall");
  scene.resolution = {48, 27};
  EmbreeDevice device;
  RayScene rays(scene, device);
  AoSettings s;
  s.radii = {1.0};
  s.maxSamples = 256;
  const AoTruth hf = computeAoTruth(rays, s, AoReference::HeightField, nullptr);
  const AoTruth rt = computeAoTruth(rays, s, AoReference::RayTraced, nullptr);
  auto h = hf.result.images[0].channel("ao.V");
  auto r = rt.result.images[0].channel("ao.V");
  int compared = 0;
  double meanAbs = 0.0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    if (std::isnan(r[i])) {
      EXPECT_TRUE(std::isnan(h[i]));
      continue;
    }
    EXPECT_TRUE(h[i] >= 0.0f && h[i] <= 1.0f);
    meanAbs += std::abs(h[i] - r[i]);
    ++compared;
  }
  // The corner is fully on screen in the middle: the height field knows most of it.
  EXPECT_LT(meanAbs / compared, 0.02);
}

}  // namespace
}  // namespace fxt::gt_cache_test
