// A VkPipelineCache kept on disk between runs, one file per device (vendor, device id and the
// driver's cache UUID in its name), so repeated runs skip the driver's shader compilation.
#pragma once

#include <filesystem>

#include "effects/vulkan/vk_handle.h"

namespace fxt::vk {

// $XDG_CACHE_HOME/fxtruth/vulkan, else ~/.cache/fxtruth/vulkan; empty when neither is known.
[[nodiscard]] std::filesystem::path defaultPipelineCacheDir();

class PipelineCache {
 public:
  // Loads the device's cache file from `dir` when it exists and its header matches the device
  // (anything else starts an empty cache: a stale file is never an error). Empty `dir`: the cache
  // lives in memory only.
  PipelineCache(VkDevice device, const VkPhysicalDeviceProperties& properties,
                const std::filesystem::path& dir);
  PipelineCache(const PipelineCache&) = delete;
  PipelineCache& operator=(const PipelineCache&) = delete;
  // Saves (temporary file + rename, so a crash never leaves half a file); a failure to save is
  // logged, not thrown: the cache only saves time.
  ~PipelineCache();

  [[nodiscard]] VkPipelineCache handle() const { return cache_.get(); }
  [[nodiscard]] const std::filesystem::path& file() const { return file_; }
  // Bytes read from the file at start (0: started empty).
  [[nodiscard]] std::size_t loadedBytes() const { return loadedBytes_; }
  void save() const;

 private:
  VkDevice device_;
  std::filesystem::path file_;
  std::size_t loadedBytes_ = 0;
  UniquePipelineCache cache_;
};

}  // namespace fxt::vk
