// The memory estimates against what the jobs really allocate (their images' planes), and the
// refusal at the top of each job: over budget, nothing is traced or allocated.
#include "core/memory_estimate.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <functional>

#include "core/error.h"
#include "groundtruth/ao_truth.h"
#include "groundtruth/gbuffer.h"
#include "groundtruth/mb_truth.h"
#include "scenes/scene_library.h"

namespace fxt::memory_estimate_test {
namespace {

using ::testing::HasSubstr;

std::uint64_t imageBytes(const Image& image) {
  return image.channelNames().size() * image.pixelCount() * sizeof(float);
}

// The estimate's image parts (everything but the per-worker sample state).
std::uint64_t imageParts(const MemoryEstimate& e) {
  std::uint64_t total = 0;
  for (const auto& [what, bytes] : e.parts) total += what.find("sample state") == std::string::npos ? bytes : 0;
  return total;
}

TEST(MemoryEstimate, CountsThePlanesTheJobsAllocate) {
  Scene scene = loadScene("cornell-box");
  scene.resolution = {40, 24};
  EmbreeDevice device;
  RayScene rays(scene, device);
  const Image gbuffer = renderGBuffer(rays);
  EXPECT_EQ(gbufferMemory(scene.resolution).bytes(), imageBytes(gbuffer));

  AoSettings ao;
  ao.radii = {0.25, 0.5, 1.0};
  ao.minSamples = ao.maxSamples = 32;
  ao.replicates = 4;
  std::uint64_t aoBytes = 0;
  for (const Image& image : computeAoTruth(rays, ao, AoReference::RayTraced, nullptr).result.images) {
    aoBytes += imageBytes(image);
  }
  EXPECT_EQ(imageParts(aoTruthMemory(scene.resolution, ao.radii.size(), ao.maxSamples, false)), aoBytes);
  // The height field holds its G-buffer beside the same images.
  EXPECT_EQ(imageParts(aoTruthMemory(scene.resolution, ao.radii.size(), ao.maxSamples, true)),
            aoBytes + imageBytes(gbuffer));

  MbSettings mb;
  mb.minSamples = mb.maxSamples = 16;
  mb.replicates = 4;
  const MbTruth truth = computeMbTruth(rays, mb, nullptr);
  ASSERT_FALSE(truth.sharpFrame);
  EXPECT_EQ(imageParts(mbTruthMemory(scene.resolution, mb.maxSamples, true)),
            imageBytes(truth.sharp) + imageBytes(truth.blurred));
}

TEST(MemoryEstimate, EachJobRefusesUpFrontOverBudget) {
  Scene scene = loadScene("cornell-box");
  scene.resolution = {4096, 4096};  // 0.9 GiB of G-buffer: far over a 64 MiB budget
  EmbreeDevice device;
  RayScene rays(scene, device);
  const char* outer = std::getenv("FXTRUTH_MEMORY_BUDGET");
  const std::string saved = outer ? outer : "";
  ::setenv("FXTRUTH_MEMORY_BUDGET", "64M", 1);
  auto messageOf = [](const std::function<void()>& job) {
    try {
      job();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("not refused");
  };
  EXPECT_THAT(messageOf([&] { (void)renderGBuffer(rays); }), HasSubstr("G-buffer at 4096x4096 needs about"));
  EXPECT_THAT(messageOf([&] { (void)computeAoTruth(rays, AoSettings{}, AoReference::RayTraced, nullptr); }),
              HasSubstr("AO truth at 4096x4096 needs about"));
  EXPECT_THAT(messageOf([&] { (void)computeAoTruth(rays, AoSettings{}, AoReference::HeightField, nullptr); }),
              HasSubstr("height-field AO reference at 4096x4096"));
  EXPECT_THAT(messageOf([&] { (void)computeMbTruth(rays, MbSettings{}, nullptr); }),
              HasSubstr("motion-blur truth at 4096x4096"));
  if (outer) {
    ::setenv("FXTRUTH_MEMORY_BUDGET", saved.c_str(), 1);
  } else {
    ::unsetenv("FXTRUTH_MEMORY_BUDGET");
  }
}

}  // namespace
}  // namespace fxt::memory_estimate_test
