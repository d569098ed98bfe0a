#include "effects/vulkan/pipeline_cache.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <vector>

#include "core/error.h"
#include "effects/vulkan/vk_result.h"
#include "effects/vulkan/vk_struct.h"

namespace fxt::vk {

namespace {

std::string hex(const std::uint8_t* bytes, std::size_t n) {
  std::string out;
  for (std::size_t i = 0; i < n; ++i) out += fmt::format("{:02x}", bytes[i]);
  return out;
}

// The header Vulkan defines for every cache blob (VkPipelineCacheHeaderVersionOne): a blob
// from another driver or device must not be handed to this one.
bool headerMatches(const std::vector<char>& blob, const VkPhysicalDeviceProperties& properties) {
  VkPipelineCacheHeaderVersionOne header{};
  if (blob.size() < sizeof(header)) return false;
  std::memcpy(&header, blob.data(), sizeof(header));
  return header.headerVersion == VK_PIPELINE_CACHE_HEADER_VERSION_ONE &&
         header.vendorID == properties.vendorID && header.deviceID == properties.deviceID &&
         std::memcmp(header.pipelineCacheUUID, properties.pipelineCacheUUID, VK_UUID_SIZE) == 0;
}

}  // namespace

std::filesystem::path defaultPipelineCacheDir() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) {
    return std::filesystem::path(xdg) / "fxtruth" / "vulkan";
  }
  if (const char* home = std::getenv("HOME"); home && *home) {
    return std::filesystem::path(home) / ".cache" / "fxtruth" / "vulkan";
  }
  return {};
}

PipelineCache::PipelineCache(VkDevice device, const VkPhysicalDeviceProperties& properties,
                             const std::filesystem::path& dir)
    : device_(device) {
  std::vector<char> blob;
  if (!dir.empty()) {
    file_ = dir / fmt::format("pipelines-{:04x}-{:04x}-{}.bin", properties.vendorID,
                              properties.deviceID, hex(properties.pipelineCacheUUID, VK_UUID_SIZE));
    std::ifstream in(file_, std::ios::binary);
    if (in) blob.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (!blob.empty() && !headerMatches(blob, properties)) {
      spdlog::debug("pipeline cache {}: header does not match this device; starting empty",
                    file_.string());
      blob.clear();
    }
  }
  auto info = vkStruct<VkPipelineCacheCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO);
  info.initialDataSize = blob.size();
  info.pInitialData = blob.empty() ? nullptr : blob.data();
  VkPipelineCache cache = VK_NULL_HANDLE;
  FXT_VK_CHECK(vkCreatePipelineCache(device, &info, nullptr, &cache));
  cache_ = UniquePipelineCache(device, cache);
  loadedBytes_ = blob.size();
}

PipelineCache::~PipelineCache() {
  try {
    save();
  } catch (const std::exception& e) {
    spdlog::warn("pipeline cache not saved: {}", e.what());
  }
}

void PipelineCache::save() const {
  if (file_.empty()) return;
  std::size_t size = 0;
  FXT_VK_CHECK(vkGetPipelineCacheData(device_, cache_.get(), &size, nullptr));
  std::vector<char> blob(size);
  FXT_VK_CHECK(vkGetPipelineCacheData(device_, cache_.get(), &size, blob.data()));
  blob.resize(size);
  std::error_code ec;
  std::filesystem::create_directories(file_.parent_path(), ec);
  if (ec)
    throw makeError("{}: cannot create the folder: {}", file_.parent_path().string(), ec.message());
  // A name of this process's own: test processes running side by side share the cache folder.
  const auto temp = std::filesystem::path(fmt::format("{}.{}.tmp", file_.string(), ::getpid()));
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    out.write(blob.data(), static_cast<std::streamsize>(blob.size()));
    if (!out) throw makeError("{}: cannot write", temp.string());
  }
  std::filesystem::rename(temp, file_, ec);
  if (ec) throw makeError("{}: cannot replace: {}", file_.string(), ec.message());
}

}  // namespace fxt::vk
