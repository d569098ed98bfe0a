// The headless Vulkan runner on lavapipe: device selection, images and buffers up and down,
// specialization and push constants, timestamps, the pipeline cache on disk, validation, and
// VkResults reported by name.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <numeric>

#include "effects/motionblur/motion_blur_effect.h"
#include "effects/vulkan/command_recorder.h"
#include "effects/vulkan/device_selection.h"
#include "effects/vulkan/glsl_compiler.h"
#include "effects/vulkan/timestamp_pool.h"
#include "effects/vulkan/vk_result.h"
#include "effects/vulkan/vulkan_context.h"
#include "effects_test_support.h"
#include "support/temp_dir.h"

namespace fxt::vk {
namespace {

using fxt::testing::lavapipe;
using ::testing::HasSubstr;

DeviceInfo fakeDevice(int index, std::string name, VkDriverId driver,
                      std::vector<std::string> unsuitable = {}) {
  DeviceInfo d;
  d.index = index;
  d.name = std::move(name);
  d.driverId = driver;
  d.apiVersion = VK_API_VERSION_1_3;
  d.unsuitable = std::move(unsuitable);
  return d;
}

std::string selectionError(const std::vector<DeviceInfo>& devices, std::string_view selector) {
  try {
    (void)selectDevice(devices, selector);
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "selected a device for '" << selector << "'";
  return {};
}

TEST(DeviceSelection, LavapipeByDefaultOthersByIndexOrName) {
  const std::vector<DeviceInfo> devices = {
      fakeDevice(0, "NVIDIA H100 80GB HBM3", VK_DRIVER_ID_NVIDIA_PROPRIETARY),
      fakeDevice(1, "llvmpipe (LLVM 15.0.6, 256 bits)", VK_DRIVER_ID_MESA_LLVMPIPE),
      fakeDevice(2, "Old GPU", VK_DRIVER_ID_MESA_RADV, {"Vulkan 1.3 required"})};
  EXPECT_EQ(selectDevice(devices, "").index, 1);
  EXPECT_EQ(selectDevice(devices, "0").index, 0);
  EXPECT_EQ(selectDevice(devices, "h100").index, 0);
  EXPECT_EQ(selectDevice(devices, "LLVMpipe").index, 1);

  const std::string unusable = selectionError(devices, "old");
  EXPECT_THAT(unusable, HasSubstr("Vulkan 1.3 required"));
  EXPECT_THAT(selectionError(devices, "7"), HasSubstr("no Vulkan device has that index"));
  EXPECT_THAT(selectionError(devices, "99999999999999999999"),
              HasSubstr("no Vulkan device has that index"));
  const std::string unknown = selectionError(devices, "radeon");
  EXPECT_THAT(unknown, HasSubstr("[0] NVIDIA H100"));  // the error lists every device
  EXPECT_THAT(unknown, HasSubstr("[1] llvmpipe"));
}

TEST(DeviceSelection, NoDeviceNamesThePackageThatProvidesLavapipe) {
  EXPECT_THAT(selectionError({}, ""), HasSubstr("mesa-vulkan-drivers"));
  const std::vector<DeviceInfo> gpuOnly = {fakeDevice(0, "Some GPU", VK_DRIVER_ID_MESA_RADV)};
  EXPECT_THAT(selectionError(gpuOnly, ""), HasSubstr("mesa-vulkan-drivers"));
}

TEST(VkResult, ReportedByName) {
  EXPECT_STREQ(resultName(VK_ERROR_DEVICE_LOST), "VK_ERROR_DEVICE_LOST");
  EXPECT_STREQ(resultName(VK_ERROR_OUT_OF_POOL_MEMORY), "VK_ERROR_OUT_OF_POOL_MEMORY");
  EXPECT_STREQ(resultName(static_cast<VkResult>(-12345)), "VkResult(-12345)");
  try {
    FXT_VK_CHECK(static_cast<VkResult>(VK_ERROR_FEATURE_NOT_PRESENT));
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("VK_ERROR_FEATURE_NOT_PRESENT"));
  }
}

TEST(VulkanContext, OpensLavapipeByDefaultAndByName) {
  const DeviceInfo& info = lavapipe().info();
  EXPECT_TRUE(info.isLavapipe()) << info.describe();
  EXPECT_GE(info.apiVersion, VK_API_VERSION_1_3);
  EXPECT_GT(info.timestampPeriodNs, 0.0);
  EXPECT_GT(info.timestampValidBits, 0u);
  EXPECT_THAT(info.describe(), HasSubstr("llvmpipe"));

  VulkanOptions byName;
  byName.device = "llvmpipe";
  byName.pipelineCacheDir.clear();
  EXPECT_EQ(VulkanContext(byName).info().index, info.index);

  VulkanOptions missing;
  missing.device = "no-such-gpu";
  try {
    VulkanContext context(missing);
    FAIL() << "opened " << context.info().name;
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("no-such-gpu"));
    EXPECT_THAT(e.what(), HasSubstr("llvmpipe"));  // lists what there is
  }
}

template <typename T>
std::vector<T> iota(std::size_t n, T start) {
  std::vector<T> v(n);
  std::iota(v.begin(), v.end(), start);
  return v;
}

TEST(VulkanRunner, ImagesAndBuffersGoUpAndComeBackUnchanged) {
  const VulkanContext& context = lavapipe();
  CommandRecorder commands(context);
  const auto texels = iota<float>(13 * 7 * 4, -100.5f);
  GpuImage rgba(context, 13, 7, VK_FORMAT_R32G32B32A32_SFLOAT);
  GpuImage rg(context, 13, 7, VK_FORMAT_R32G32_SFLOAT);
  GpuImage r(context, 13, 7, VK_FORMAT_R32_SFLOAT);
  const auto bytes = std::as_bytes(std::span(texels));
  commands.upload(rgba, bytes);
  commands.upload(rg, bytes.first(rg.byteSize()));
  commands.upload(r, bytes.first(r.byteSize()));
  GpuBuffer buffer(context, 1000,
                   VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT |
                       VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                   BufferMemory::DeviceLocal);
  commands.upload(buffer, bytes.first(1000));
  const Readback backs[] = {commands.download(rgba), commands.download(rg), commands.download(r),
                            commands.download(buffer)};
  commands.submitAndWait();
  const std::size_t sizes[] = {rgba.byteSize(), rg.byteSize(), r.byteSize(), 1000};
  for (int i = 0; i < 4; ++i) {
    const auto back = commands.read(backs[i]);
    ASSERT_EQ(back.size(), sizes[i]);
    EXPECT_EQ(0, std::memcmp(back.data(), bytes.data(), sizes[i])) << i;
  }
}

// out[i] = in[i] * SCALE (specialization constant) + push.offset, over two dispatches with a
// barrier between them; and the pass is timed.
TEST(VulkanRunner, SpecializationAndPushConstantsReachTheShader) {
  fxt::testing::TempDir dir;
  dir.write("scale.comp", R"(#version 460
layout(local_size_x = 64) in;
layout(constant_id = 7) const float SCALE = 1.0;
layout(push_constant) uniform Push { float offset; uint count; } push;
layout(set = 0, binding = 0) readonly buffer In { float v[]; } src;
layout(set = 0, binding = 1) buffer Out { float v[]; } dst;
void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i < push.count) dst.v[i] = src.v[i] * SCALE + push.offset;
}
)");
  const VulkanContext& context = lavapipe();
  const CompiledShader shader = GlslCompiler(dir.path()).compile("scale.comp");
  ComputePipelineDesc desc;
  desc.name = "scale";
  desc.spirv = shader.spirv;
  desc.bindings = {DescriptorKind::StorageBuffer, DescriptorKind::StorageBuffer};
  desc.pushConstantBytes = 8;
  desc.specialization.set(7, 3.0f);
  const ComputePipeline pipeline(context, desc);

  constexpr std::uint32_t kCount = 1000;
  const auto input = iota<float>(kCount, 0.0f);
  const VkBufferUsageFlags usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT |
                                   VK_BUFFER_USAGE_TRANSFER_SRC_BIT |
                                   VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  GpuBuffer a(context, kCount * 4, usage, BufferMemory::DeviceLocal);
  GpuBuffer b(context, kCount * 4, usage, BufferMemory::DeviceLocal);
  GpuBuffer c(context, kCount * 4, usage, BufferMemory::DeviceLocal);
  CommandRecorder commands(context);
  TimestampPool timestamps(context, 1);
  timestamps.reset(commands.handle());
  commands.upload(a, std::as_bytes(std::span(input)));
  struct {
    float offset;
    std::uint32_t count;
  } push{0.5f, kCount};
  timestamps.begin(commands.handle(), "scale");
  const Resource first[] = {&a, &b};
  commands.dispatch(pipeline, first, std::as_bytes(std::span(&push, 1)), (kCount + 63) / 64, 1);
  commands.computeBarrier();
  const Resource second[] = {&b, &c};
  commands.dispatch(pipeline, second, std::as_bytes(std::span(&push, 1)), (kCount + 63) / 64, 1);
  timestamps.end(commands.handle());
  const Readback back = commands.download(c);
  commands.submitAndWait();

  std::vector<float> out(kCount);
  std::memcpy(out.data(), commands.read(back).data(), kCount * 4);
  for (std::uint32_t i = 0; i < kCount; ++i) {
    ASSERT_EQ(out[i], (float(i) * 3.0f + 0.5f) * 3.0f + 0.5f) << i;
  }
  const auto times = timestamps.results();
  ASSERT_EQ(times.size(), 1u);
  EXPECT_EQ(times[0].pass, "scale");
  EXPECT_GT(times[0].nanoseconds, 0.0);
  EXPECT_LT(times[0].nanoseconds, 10e9);
}

TEST(VulkanRunner, PipelineCacheIsWrittenAndReadBack) {
  fxt::testing::TempDir dir;
  VulkanOptions options;
  options.pipelineCacheDir = dir / "cache";
  std::filesystem::path file;
  {
    const VulkanContext context(options);
    EXPECT_EQ(context.pipelineCacheFile().loadedBytes(), 0u);
    file = context.pipelineCacheFile().file();
  }
  ASSERT_TRUE(std::filesystem::exists(file)) << file;
  EXPECT_GE(std::filesystem::file_size(file), sizeof(VkPipelineCacheHeaderVersionOne));
  {
    const VulkanContext context(options);
    EXPECT_EQ(context.pipelineCacheFile().loadedBytes(), std::filesystem::file_size(file));
  }
  // A file from another device (here: garbage) is ignored, never an error.
  std::ofstream(file, std::ios::binary | std::ios::trunc) << "not a pipeline cache";
  const VulkanContext context(options);
  EXPECT_EQ(context.pipelineCacheFile().loadedBytes(), 0u);
}

// The Khronos validation layer watches a full run of the motion blur (bootstrap installs
// vulkan-validationlayers); any error it reports fails the test.
TEST(VulkanRunner, MotionBlurRunsCleanUnderValidation) {
  VulkanOptions options;
  options.validation = Validation::On;
  options.pipelineCacheDir.clear();
  const VulkanContext context(options);
  ASSERT_TRUE(context.validationEnabled());
  fxt::testing::SyntheticField field;
  field.velocity = [](int x, int) { return glm::vec2(x < 20 ? 7.0f : 0.0f, 2.0f); };
  const MotionBlurEffect effect(context, fxt::testing::builtinShaders(), kMotionBlurDx11);
  const MotionBlurRun run =
      effect.run(fxt::testing::syntheticInputs(37, 23, field), {.keepIntermediates = true});
  EXPECT_EQ(run.passTimes.size(), 4u);
  EXPECT_EQ(context.validationErrors(), 0);
}

}  // namespace
}  // namespace fxt::vk
