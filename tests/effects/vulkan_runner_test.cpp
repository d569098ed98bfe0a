// The headless Vulkan runner on lavapipe: device selection, images and buffers up and down,
// specialization and push constants, timestamps, the pipeline cache on disk, validation, and
// VkResults reported by name.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <limits>
#include <optional>
#include <fstream>
#include <iterator>
#include <numeric>
#include <string_view>
#include <thread>

#include "core/content_hash.h"
#include "effects/motionblur/motion_blur_effect.h"
#include "effects/vulkan/buffer_pool.h"
#include "effects/vulkan/command_recorder.h"
#include "effects/vulkan/device_selection.h"
#include "effects/vulkan/glsl_compiler.h"
#include "effects/vulkan/output_check.h"
#include "effects/vulkan/pipeline_memo.h"
#include "effects/vulkan/shader_timeout.h"
#include "effects/vulkan/timestamp_pool.h"
#include "effects/vulkan/vk_result.h"
#include "effects/vulkan/vulkan_context.h"
#include "effects_test_support.h"
#include "support/temp_dir.h"

namespace fxt::vk::vulkan_runner_test {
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

// out[i] = in[i] * SCALE (a specialization constant) + push.offset.
constexpr const char* kScaleShader = R"(#version 460
layout(local_size_x = 64) in;
layout(constant_id = 7) const float SCALE = 1.0;
layout(push_constant) uniform Push { float offset; uint count; } push;
layout(set = 0, binding = 0) readonly buffer In { float v[]; } src;
layout(set = 0, binding = 1) buffer Out { float v[]; } dst;
void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i < push.count) dst.v[i] = src.v[i] * SCALE + push.offset;
}
)";

// kScaleShader over two dispatches with a barrier between them; and the pass is timed.
TEST(VulkanRunner, SpecializationAndPushConstantsReachTheShader) {
  fxt::testing::TempDir dir;
  dir.write("scale.comp", kScaleShader);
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

std::string readBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void writeBytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

// The file format, as pipeline_cache.cpp documents it: magic line, blob size, blob hash, blob.
constexpr std::string_view kCacheMagic = "fxtruth pipeline cache 1\n";
constexpr std::size_t kCachePreamble = kCacheMagic.size() + 8 + 32;

std::string cacheFile(const std::string& blob) {
  std::string out(kCacheMagic);
  const std::uint64_t size = blob.size();
  out.append(reinterpret_cast<const char*>(&size), sizeof(size));
  out += ContentHash().bytes(blob.data(), blob.size()).hex();
  return out + blob;
}

// A cache saved by one context is read back by the next, with nothing left beside it.
// out[i] = in[i] * SCALE + push.offset through `pipeline`, for four values.
std::vector<float> scaled(const VulkanContext& context, const ComputePipeline& pipeline) {
  const std::vector<float> input{1.0f, 2.0f, 3.0f, 4.0f};
  const VkBufferUsageFlags usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT |
                                   VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  GpuBuffer a(context, 16, usage, BufferMemory::DeviceLocal);
  GpuBuffer b(context, 16, usage, BufferMemory::DeviceLocal);
  CommandRecorder commands(context);
  commands.upload(a, std::as_bytes(std::span(input)));
  struct {
    float offset;
    std::uint32_t count;
  } push{0.5f, 4};
  const Resource resources[] = {&a, &b};
  commands.dispatch(pipeline, resources, std::as_bytes(std::span(&push, 1)), 1, 1);
  const Readback back = commands.download(b);
  commands.submitAndWait();
  std::vector<float> out(4);
  std::memcpy(out.data(), commands.read(back).data(), 16);
  return out;
}

TEST(PipelineMemo, OneDefinitionIsMadeOnceWhateverItIsCalled) {
  fxt::testing::TempDir dir;
  dir.write("scale.comp", kScaleShader);
  VulkanOptions options;
  options.pipelineCacheDir.clear();
  const VulkanContext context(options);
  const CompiledShader shader = GlslCompiler(dir.path()).compile("scale.comp");
  auto desc = [&](const char* name, float scale) {
    ComputePipelineDesc d;
    d.name = name;
    d.spirv = shader.spirv;
    d.bindings = {DescriptorKind::StorageBuffer, DescriptorKind::StorageBuffer};
    d.pushConstantBytes = 8;
    d.specialization.set(7, scale);
    return d;
  };
  const ComputePipeline first(context, desc("first", 3.0f));
  const ComputePipeline again(context, desc("again", 3.0f));
  EXPECT_EQ(first.handle(), again.handle());
  EXPECT_EQ(first.layout(), again.layout());
  EXPECT_EQ(again.name(), "again") << "errors and timings keep each pass's own name";
  EXPECT_EQ(context.pipelines().made(), 1u);
  EXPECT_EQ(context.pipelines().found(), 1u);
  // Another specialization constant is another pipeline, and each computes with its own.
  const ComputePipeline other(context, desc("other", 2.0f));
  EXPECT_NE(other.handle(), first.handle());
  EXPECT_EQ(context.pipelines().made(), 2u);
  EXPECT_THAT(scaled(context, again), ::testing::ElementsAre(3.5f, 6.5f, 9.5f, 12.5f));
  EXPECT_THAT(scaled(context, other), ::testing::ElementsAre(2.5f, 4.5f, 6.5f, 8.5f));
  // So is another layout of the same code.
  ComputePipelineDesc wider = desc("wider", 3.0f);
  wider.pushConstantBytes = 16;
  EXPECT_NE(ComputePipeline(context, wider).handle(), first.handle());
  EXPECT_EQ(context.pipelines().made(), 3u);
}

TEST(PipelineMemo, KeepsTheMostRecentlyUsedAndNothingThatFailed) {
  PipelineMemo memo(2);
  int made = 0;
  auto make = [&made] {
    ++made;
    return PipelineMemo::Objects{};
  };
  const auto a = memo.find("a", make);
  (void)memo.find("b", make);
  EXPECT_EQ(memo.find("a", make), a) << "a found again, and now the most recent";
  const auto c = memo.find("c", make);  // b, the least recent, goes
  EXPECT_EQ(made, 3);
  EXPECT_EQ(memo.find("a", make), a);
  (void)memo.find("b", make);  // made again; c goes
  EXPECT_EQ(made, 4);
  EXPECT_EQ(c.use_count(), 1) << "what was evicted lives on with whoever holds it";
  EXPECT_THROW((void)memo.find("x", []() -> PipelineMemo::Objects { throw Error("no"); }), Error);
  (void)memo.find("x", make);
  EXPECT_EQ(made, 5) << "a failed make is not kept";
  EXPECT_EQ(memo.made(), 5u);
  EXPECT_EQ(memo.found(), 2u);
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
  const std::string saved = readBytes(file);
  ASSERT_GE(saved.size(), kCachePreamble + sizeof(VkPipelineCacheHeaderVersionOne));
  EXPECT_EQ(saved.substr(0, kCacheMagic.size()), kCacheMagic);
  {
    const VulkanContext context(options);
    EXPECT_EQ(context.pipelineCacheFile().loadedBytes(), saved.size() - kCachePreamble);
  }
  for (const auto& entry : std::filesystem::directory_iterator(dir / "cache")) {
    EXPECT_EQ(entry.path(), file) << "left behind";
  }
}

// Every way the file can be broken starts an empty cache and the run goes on: the driver is
// never handed bytes that fail the file's checksum or the device's header.
TEST(VulkanRunner, ABrokenPipelineCacheFileIsHarmless) {
  fxt::testing::TempDir dir;
  VulkanOptions options;
  options.pipelineCacheDir = dir / "cache";
  std::filesystem::path file;
  {
    const VulkanContext context(options);
    file = context.pipelineCacheFile().file();
  }
  const std::string good = readBytes(file);
  const std::string blob = good.substr(kCachePreamble);
  std::string flipped = good;
  flipped.back() = static_cast<char>(flipped.back() ^ 0x5a);
  std::string otherDevice = blob;  // intact file, but the header names another vendor
  otherDevice[8] = static_cast<char>(otherDevice[8] ^ 0xff);  // vendorID
  std::string hugeHeader = blob;  // headerSize past the end of the blob
  hugeHeader[0] = hugeHeader[1] = hugeHeader[2] = hugeHeader[3] = '\xff';
  std::string randomBytes;
  for (int i = 0; i < 4096; ++i) randomBytes += static_cast<char>((i * 2654435761u) >> 13);
  const std::pair<const char*, std::string> cases[] = {
      {"empty", ""},
      {"random bytes", randomBytes},
      {"truncated preamble", good.substr(0, 20)},
      {"truncated blob", good.substr(0, good.size() - 3)},
      {"corrupted blob", flipped},
      {"a bare driver blob (the old format)", blob},
      {"another device's header", cacheFile(otherDevice)},
      {"a header longer than the blob", cacheFile(hugeHeader)},
      {"a blob shorter than a header", cacheFile(blob.substr(0, 8))},
  };
  for (const auto& [what, bytes] : cases) {
    writeBytes(file, bytes);
    const VulkanContext context(options);
    EXPECT_EQ(context.pipelineCacheFile().loadedBytes(), 0u) << what;
    // The context still builds and runs pipelines.
    const MotionBlurEffect effect(context, fxt::testing::builtinShaders(), kMotionBlurCurrentGen);
    EXPECT_EQ(effect.run(fxt::testing::syntheticInputs(9, 7, {})).passTimes.size(), 4u) << what;
  }
  writeBytes(file, good);  // and the intact file is still taken
  EXPECT_GT(VulkanContext(options).pipelineCacheFile().loadedBytes(), 0u);
}

// A folder where the cache file goes (or any other non-file) is warned about and left alone:
// the run goes on without the on-disk cache.
TEST(VulkanRunner, APipelineCachePathThatIsAFolderIsLeftAlone) {
  fxt::testing::TempDir dir;
  VulkanOptions options;
  options.pipelineCacheDir = dir / "cache";
  std::filesystem::path file;
  {
    const VulkanContext context(options);
    file = context.pipelineCacheFile().file();
  }
  std::filesystem::remove(file);
  std::filesystem::create_directories(file / "inside");
  {
    const VulkanContext context(options);
    EXPECT_EQ(context.pipelineCacheFile().loadedBytes(), 0u);
    EXPECT_TRUE(context.pipelineCacheFile().file().empty());
    const MotionBlurEffect effect(context, fxt::testing::builtinShaders(), kMotionBlurCurrentGen);
    EXPECT_EQ(effect.run(fxt::testing::syntheticInputs(9, 7, {})).passTimes.size(), 4u);
  }
  EXPECT_TRUE(std::filesystem::is_directory(file / "inside"));
  // The cache folder itself a file: saving fails, with a warning, not an error.
  fxt::testing::TempDir other;
  options.pipelineCacheDir = other.write("not-a-folder", "x");
  EXPECT_NO_THROW(VulkanContext{options});
}

// Saves racing each other from several threads (and, the same way, processes: each temporary
// file has a name of its own) always leave one whole file.
TEST(VulkanRunner, PipelineCacheSavesAreAtomic) {
  fxt::testing::TempDir dir;
  VulkanOptions options;
  options.pipelineCacheDir = dir / "cache";
  const VulkanContext context(options);
  std::vector<std::thread> savers;
  std::atomic<int> failures{0};
  for (int t = 0; t < 4; ++t) {
    savers.emplace_back([&] {
      for (int i = 0; i < 25; ++i) {
        try {
          context.pipelineCacheFile().save();
        } catch (const std::exception&) {
          ++failures;
        }
      }
    });
  }
  for (auto& t : savers) t.join();
  EXPECT_EQ(failures.load(), 0);
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir / "cache")) {
    EXPECT_EQ(entry.path(), context.pipelineCacheFile().file());
    ++files;
  }
  EXPECT_EQ(files, 1);
  const std::string saved = readBytes(context.pipelineCacheFile().file());
  EXPECT_EQ(saved, cacheFile(saved.substr(kCachePreamble)));  // size and checksum agree
}

// The Khronos validation layer watches a full run of the motion blur (bootstrap installs
// vulkan-validationlayers); any error it reports fails the test.
// The layer watches debug builds by default and release ones only when asked: it cost the main
// job a tenth of its time. (The release test preset asks, so the tests keep it.)
TEST(VulkanContext, ValidationByDefaultInDebugBuildsOrWhenTheEnvironmentAsks) {
  VulkanOptions options;
  options.pipelineCacheDir.clear();
  // The layer is installed (tools/bootstrap.sh: vulkan-validationlayers; the test below needs it).
  ::unsetenv("FXTRUTH_VULKAN_VALIDATION");
  EXPECT_EQ(VulkanContext(options).validationEnabled(), FXTRUTH_VALIDATION_BY_DEFAULT != 0);
  ::setenv("FXTRUTH_VULKAN_VALIDATION", "1", 1);
  EXPECT_TRUE(VulkanContext(options).validationEnabled());
  ::setenv("FXTRUTH_VULKAN_VALIDATION", "0", 1);
  EXPECT_FALSE(VulkanContext(options).validationEnabled());
  ::unsetenv("FXTRUTH_VULKAN_VALIDATION");
}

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

// --- Outputs a shader never wrote, or wrote NaN to ------------------------------------------

// What prepareForCompute leaves, bit for bit, in every format the effects use.
TEST(VulkanRunner, PreparedImagesHoldTheUnwrittenPatternInEveryChannel) {
  const VulkanContext& context = lavapipe();
  CommandRecorder commands(context);
  GpuImage rgba(context, 13, 7, VK_FORMAT_R32G32B32A32_SFLOAT);
  GpuImage rg(context, 300, 2, VK_FORMAT_R32G32_SFLOAT);  // larger than the first: a new fill
  GpuImage r(context, 5, 3, VK_FORMAT_R32_SFLOAT);
  // An image that held data before is filled over.
  const auto old = iota<float>(5 * 3, 1.0f);
  commands.upload(r, std::as_bytes(std::span(old)));
  const Readback backs[] = {(commands.prepareForCompute(rgba), commands.download(rgba)),
                            (commands.prepareForCompute(rg), commands.download(rg)),
                            (commands.prepareForCompute(r), commands.download(r))};
  commands.submitAndWait();
  for (const Readback& back : backs) {
    const auto bytes = commands.read(back);
    std::vector<std::uint32_t> words(bytes.size() / 4);
    std::memcpy(words.data(), bytes.data(), bytes.size());
    for (std::size_t i = 0; i < words.size(); ++i) ASSERT_EQ(words[i], kUnwrittenBits) << i;
  }
  EXPECT_TRUE(std::isnan(std::bit_cast<float>(kUnwrittenBits)));
}

std::vector<std::byte> asBytes(const std::vector<float>& values) {
  std::vector<std::byte> out(values.size() * sizeof(float));
  std::memcpy(out.data(), values.data(), out.size());
  return out;
}

TEST(OutputCheck, CountsUnwrittenAndNonFiniteTexelsAndFindsTheFirst) {
  const float unwritten = std::bit_cast<float>(kUnwrittenBits);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  // 4 x 3 texels of 2 channels.
  std::vector<float> v(4 * 3 * 2, 0.5f);
  const auto set = [&](int x, int y, float a, float b) {
    v[static_cast<std::size_t>((y * 4 + x) * 2)] = a;
    v[static_cast<std::size_t>((y * 4 + x) * 2 + 1)] = b;
  };
  set(3, 0, unwritten, unwritten);  // never written
  set(1, 2, unwritten, unwritten);
  set(2, 1, 0.25f, nan);            // written, NaN in channel 1
  set(0, 2, -inf, 1.0f);
  set(1, 1, unwritten, 0.0f);       // one channel with the pattern is a NaN that was written
  const auto bytes = asBytes(v);
  OutputScan all = scanOutput(bytes, 4, 3, 2, {0, 0, 4, 3});
  EXPECT_EQ(all.texels, 12u);
  EXPECT_EQ(all.unwritten, 2u);
  EXPECT_EQ(all.unwrittenX, 3);
  EXPECT_EQ(all.unwrittenY, 0);
  EXPECT_EQ(all.nonFinite, 3u);
  EXPECT_EQ(all.nonFiniteX, 1);  // (1, 1) comes before (2, 1) and (0, 2) in reading order
  EXPECT_EQ(all.nonFiniteY, 1);
  EXPECT_EQ(all.nonFiniteChannel, 0);
  // A region leaves out what it does not cover.
  const OutputScan part = scanOutput(bytes, 4, 3, 2, {2, 1, 2, 2});
  EXPECT_EQ(part.texels, 4u);
  EXPECT_EQ(part.unwritten, 0u);
  EXPECT_EQ(part.nonFinite, 1u);
  EXPECT_EQ(part.nonFiniteChannel, 1);
  EXPECT_TRUE(scanOutput(bytes, 4, 3, 2, {0, 0, 2, 1}).clean());

  try {
    requireCleanOutput(all, "shader /s/x.comp (pass x)");
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("shader /s/x.comp (pass x) never wrote 2 of 12 texels of its "
                                    "output (first at (3, 0))"));
    EXPECT_THAT(e.what(), HasSubstr("it wrote NaN or inf to 3 of 12 texels"));
    EXPECT_THAT(e.what(), HasSubstr("at (1, 1)"));
  }
  try {
    requireCleanOutput(part, "shader /s/x.comp (pass x)");
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("shader /s/x.comp (pass x) wrote NaN or inf to 1 of 4 texels "
                                    "of its output (first: nan in channel 1 at (2, 1))"));
  }
}

// A real dispatch that writes only x < limit, or NaN at x >= limit, on an image prepared for it.
Readback dispatchPartialWriter(CommandRecorder& commands, const ComputePipeline& pipeline,
                               GpuImage& image, std::int32_t limit, std::int32_t writeNan) {
  commands.prepareForCompute(image);
  const Resource resources[] = {&image};
  const std::int32_t push[2] = {limit, writeNan};
  commands.dispatch(pipeline, resources, std::as_bytes(std::span(push)),
                    static_cast<std::uint32_t>(image.width()),
                    static_cast<std::uint32_t>(image.height()));
  return commands.download(image);
}

TEST(OutputCheck, CatchesADispatchThatSkipsTexelsOrWritesNan) {
  fxt::testing::TempDir dir;
  dir.write("partial.comp", R"(#version 460
layout(local_size_x = 1) in;
layout(push_constant) uniform Push { int limit; int writeNan; } push;
layout(set = 0, binding = 0, rg32f) uniform writeonly image2D uOut;
void main() {
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (push.writeNan == 0 && p.x >= push.limit) return;
  const float v = p.x >= push.limit ? 0.0 / (float(p.x) - float(p.x)) : 0.5;
  imageStore(uOut, p, vec4(v, 1.0, 0.0, 0.0));
}
)");
  const VulkanContext& context = lavapipe();
  const CompiledShader shader = GlslCompiler(dir.path()).compile("partial.comp");
  ComputePipelineDesc desc;
  desc.name = "partial";
  desc.spirv = shader.spirv;
  desc.bindings = {DescriptorKind::StorageImage};
  desc.pushConstantBytes = 8;
  const ComputePipeline pipeline(context, desc);
  CommandRecorder commands(context);
  GpuImage whole(context, 10, 4, VK_FORMAT_R32G32_SFLOAT);
  GpuImage skips(context, 10, 4, VK_FORMAT_R32G32_SFLOAT);
  GpuImage nans(context, 10, 4, VK_FORMAT_R32G32_SFLOAT);
  const Readback wholeBack = dispatchPartialWriter(commands, pipeline, whole, 10, 0);
  const Readback skipsBack = dispatchPartialWriter(commands, pipeline, skips, 7, 0);
  const Readback nansBack = dispatchPartialWriter(commands, pipeline, nans, 8, 1);
  commands.submitAndWait();

  EXPECT_NO_THROW(checkPassOutput(commands, wholeBack, whole, "partial (whole)"));
  EXPECT_NO_THROW(checkPassOutput(commands, skipsBack, skips, "partial", {0, 0, 7, 4}));
  try {
    checkPassOutput(commands, skipsBack, skips, "shader partial.comp (pass p)");
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("(pass p) never wrote 12 of 40 texels of its output (first at "
                                    "(7, 0))"));
  }
  try {
    checkPassOutput(commands, nansBack, nans, "shader partial.comp (pass p)");
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("(pass p) wrote NaN or inf to 8 of 40 texels"));
    EXPECT_THAT(e.what(), HasSubstr("at (8, 0)"));
  }
}

// The pool hands a kept buffer out again (the smallest that fits, of the same kind), frees what
// would take it past its limit, and runs that reuse its buffers give the same bits.
TEST(BufferPool, ReusesBuffersAndKeepsToItsLimit) {
  const VulkanContext& context = lavapipe();
  BufferPool pool(context, 7000);
  const VkBufferUsageFlags usage =
      VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  auto big = pool.take(6000, usage, BufferMemory::Staging);
  auto small = pool.take(1000, usage, BufferMemory::Staging);
  const GpuBuffer* bigAddress = big.get();
  const GpuBuffer* smallAddress = small.get();
  pool.give(std::move(big));
  pool.give(std::move(small));
  EXPECT_EQ(pool.keptBytes(), 7000u);
  auto again = pool.take(800, usage, BufferMemory::Staging);
  EXPECT_EQ(again.get(), smallAddress);  // the smallest that fits
  auto other = pool.take(800, usage, BufferMemory::DeviceLocal);
  EXPECT_NE(other.get(), bigAddress);  // not the same kind of memory: a new one
  EXPECT_EQ(other->memory(), BufferMemory::DeviceLocal);
  auto large = pool.take(5000, usage, BufferMemory::Staging);
  EXPECT_EQ(large.get(), bigAddress);
  pool.give(std::move(large));
  pool.give(std::move(other));
  pool.give(std::move(again));  // 6000 + 800 + 1000 > 7000: this one is freed
  EXPECT_EQ(pool.keptBytes(), 6800u);
}

TEST(BufferPool, RunsThatReuseBuffersGiveTheSameBits) {
  const MotionBlurEffect effect(lavapipe(), fxt::testing::builtinShaders(), kMotionBlurDx11);
  fxt::testing::SyntheticField field;
  field.velocity = [](int x, int y) { return glm::vec2(x < 20 ? 7.0f : 0.0f, float(y % 5)); };
  field.color = [](int x, int y) { return glm::vec3(float(x % 7) / 7.0f, float(y % 3), 0.25f); };
  const MotionBlurInputs a = fxt::testing::syntheticInputs(37, 23, field);
  const MotionBlurInputs b = fxt::testing::syntheticInputs(61, 40, {});
  const MotionBlurRun first = effect.run(a, {.keepIntermediates = true});
  (void)effect.run(b);  // leaves other contents in the pooled buffers
  const MotionBlurRun second = effect.run(a, {.keepIntermediates = true});
  ASSERT_EQ(first.output.texels.size(), second.output.texels.size());
  EXPECT_EQ(0, std::memcmp(first.output.texels.data(), second.output.texels.data(),
                           first.output.texels.size() * sizeof(glm::vec4)));
  EXPECT_EQ(0, std::memcmp(first.intermediates->packed.texels.data(),
                           second.intermediates->packed.texels.data(),
                           first.intermediates->packed.texels.size() * sizeof(glm::vec4)));
}

// --- The device's limits ---------------------------------------------------------------------

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no fxt::Error";
  return {};
}

TEST(VulkanRunner, ImagesOutsideTheDeviceLimitsAreErrorsNamingTheLimit) {
  const VulkanContext& context = lavapipe();
  const auto maxSide = static_cast<int>(context.limits().maxImageDimension2D);
  constexpr VkFormat kR = VK_FORMAT_R32_SFLOAT;
  EXPECT_THAT(errorOf([&] { GpuImage(context, 0, 5, kR, "ao depth"); }),
              HasSubstr("ao depth: 0x5 texels is empty"));
  EXPECT_THAT(errorOf([&] { GpuImage(context, 4, -1, kR); }), HasSubstr("empty"));
  const std::string tooWide =
      errorOf([&] { GpuImage(context, maxSide + 1, 1, kR, "ao depth mip atlas"); });
  EXPECT_THAT(tooWide,
              HasSubstr("ao depth mip atlas: " + std::to_string(maxSide + 1) + "x1 texels"));
  EXPECT_THAT(tooWide, HasSubstr("maxImageDimension2D " + std::to_string(maxSide)));
  // Each side allowed, the whole more than one allocation may be (lavapipe: 16384^2 x 16 bytes
  // = 4 GiB against 2 GiB).
  const VkDeviceSize bytes = VkDeviceSize(maxSide) * VkDeviceSize(maxSide) * 16;
  ASSERT_GT(bytes, context.maxAllocationBytes());
  EXPECT_THAT(
      errorOf([&] { GpuImage(context, maxSide, maxSide, VK_FORMAT_R32G32B32A32_SFLOAT); }),
      HasSubstr("maxMemoryAllocationSize"));
  EXPECT_THAT(errorOf([&] {
                GpuBuffer(context, context.maxAllocationBytes() + 1,
                          VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, BufferMemory::DeviceLocal);
              }),
              HasSubstr("maxMemoryAllocationSize"));
}

TEST(VulkanRunner, TooManyWorkgroupsIsAnErrorNamingTheLimit) {
  fxt::testing::TempDir dir;
  dir.write("noop.comp", "#version 460\nlayout(local_size_x = 1) in;\nvoid main() {}\n");
  const VulkanContext& context = lavapipe();
  const CompiledShader shader = GlslCompiler(dir.path()).compile("noop.comp");
  ComputePipelineDesc desc;
  desc.name = "noop.comp";
  desc.spirv = shader.spirv;
  const ComputePipeline pipeline(context, desc);
  CommandRecorder commands(context);
  const auto& limit = context.limits().maxComputeWorkGroupCount;
  const std::string error =
      errorOf([&] { commands.dispatch(pipeline, {}, {}, 1, limit[1] + 1, 1); });
  EXPECT_THAT(error, HasSubstr("pipeline noop.comp: 1 x " + std::to_string(limit[1] + 1) + " x 1"));
  EXPECT_THAT(error, HasSubstr("maxComputeWorkGroupCount"));
  EXPECT_NO_THROW(commands.dispatch(pipeline, {}, {}, limit[0], 1, 1));
}

// --- Timeouts --------------------------------------------------------------------------------

// Sets an environment variable for one test, and puts back what was there.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value) {
      ::setenv(name, value, 1);
    } else {
      ::unsetenv(name);
    }
  }
  ~ScopedEnv() {
    if (old_) {
      ::setenv(name_, old_->c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

TEST(ShaderTimeout, ComesFromTheOptionTheEnvironmentOrTheDefault) {
  {
    const ScopedEnv env(kShaderTimeoutVariable, nullptr);
    EXPECT_EQ(shaderTimeout().count(), kDefaultShaderTimeoutSeconds);
    EXPECT_EQ(shaderTimeout(2.5).count(), 2.5);
  }
  {
    const ScopedEnv env(kShaderTimeoutVariable, "0.25");
    EXPECT_EQ(shaderTimeout().count(), 0.25);
    EXPECT_EQ(shaderTimeout(7.0).count(), 7.0);  // the option wins
  }
  for (const char* bad : {"abc", "0", "-3", "1e9", "5s", "nan", "inf"}) {
    const ScopedEnv env(kShaderTimeoutVariable, bad);
    EXPECT_THAT(errorOf([] { (void)shaderTimeout(); }),
                HasSubstr(std::string("FXTRUTH_SHADER_TIMEOUT_S=") + bad + ": expected a number"));
    // A context or compiler reads it once, at construction: a bad value stops the run early.
    EXPECT_THROW(GlslCompiler{}, Error) << bad;
  }
  EXPECT_THROW((void)shaderTimeout(0.0), Error);
  EXPECT_THROW((void)shaderTimeout(-1.0), Error);
}

// The watchdog ends the process, exit code 2, when the call it watches outlives the limit (a
// death test: the statement runs in a child process).
TEST(ShaderTimeout, AWatchdogEndsTheProcessWhenTheCallOutlivesIt) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  { const Watchdog quick(Seconds(30.0), "a quick call"); }  // returns in time: nothing happens
  EXPECT_EXIT(
      {
        const Watchdog slow(Seconds(0.2), "a test call that sleeps");
        std::this_thread::sleep_for(std::chrono::seconds(30));
      },
      ::testing::ExitedWithCode(2),
      "fxtruth: error: a test call that sleeps did not finish within 0.2 s "
      "\\(FXTRUTH_SHADER_TIMEOUT_S; default 60 s\\)");
}

// A dispatch far longer than the timeout: the submission's wait gives up at the context's
// timeout and names the pass the device is stuck in. (lavapipe stops any invocation after 65535
// loop iterations, so the length comes from the grid: 2^24 invocations of 60000 iterations.)
TEST(ShaderTimeout, ASubmissionThatDoesNotFinishEndsTheProcessNamingThePass) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  fxt::testing::TempDir dir;
  dir.write("spin.comp", R"(#version 460
layout(local_size_x = 64) in;
layout(push_constant) uniform Push { int bound; } push;
layout(set = 0, binding = 0) buffer Out { float v[]; } dst;
void main() {
  float x = float(gl_GlobalInvocationID.x & 7u);
  for (int k = 0; k < push.bound; ++k) x = fract(x * 1.618 + 0.5);
  dst.v[gl_GlobalInvocationID.x & 63u] = x;
}
)");
  const auto spin = [&dir] {
    VulkanOptions options;
    options.pipelineCacheDir.clear();
    options.shaderTimeoutSeconds = 1.0;
    const VulkanContext context(options);
    const CompiledShader shader = GlslCompiler(dir.path()).compile("spin.comp");
    ComputePipelineDesc desc;
    desc.name = "spin.comp";
    desc.spirv = shader.spirv;
    desc.bindings = {DescriptorKind::StorageBuffer};
    desc.pushConstantBytes = 4;
    const ComputePipeline pipeline(context, desc);
    GpuBuffer out(context, 64 * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, BufferMemory::DeviceLocal);
    CommandRecorder commands(context);
    TimestampPool timestamps(context, 2);
    timestamps.reset(commands.handle());
    const Resource resources[] = {&out};
    const std::int32_t quick = 10, slow = 60'000;
    timestamps.begin(commands.handle(), "warm-up");
    commands.dispatch(pipeline, resources, std::as_bytes(std::span(&quick, 1)), 1, 1);
    timestamps.end(commands.handle());
    commands.computeBarrier();
    timestamps.begin(commands.handle(), "spin");
    commands.dispatch(pipeline, resources, std::as_bytes(std::span(&slow, 1)), 4096, 64);
    timestamps.end(commands.handle());
    commands.submitAndWait(&timestamps);
  };
  EXPECT_EXIT(spin(), ::testing::ExitedWithCode(2),
              "fxtruth: error: shader pass 'spin' \\(of a submission running spin.comp\\) did not "
              "finish within 1 s");
}

}  // namespace
}  // namespace fxt::vk::vulkan_runner_test
