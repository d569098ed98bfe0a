// A VkPipelineCache kept on disk between runs, one file per device (vendor, device id and the
// driver's cache UUID in its name), so repeated runs skip the driver's shader compilation. The
// cache only saves time: a file that is missing, unreadable, truncated, corrupted (it carries a
// checksum of its own) or from another device starts an empty cache, and a path that is not a
// regular file (a folder) is warned about and left alone; neither stops a run.
#pragma once

#include <filesystem>
#include <string>

#include "effects/vulkan/vk_handle.h"

namespace fxt::vk {

// $XDG_CACHE_HOME/fxtruth/vulkan, else ~/.cache/fxtruth/vulkan; empty when neither is known.
[[nodiscard]] std::filesystem::path defaultPipelineCacheDir();

class PipelineCache {
 public:
  // Loads the device's cache file from `dir` when it exists, is intact and its header matches
  // the device (anything else starts an empty cache: a stale file is never an error). Empty
  // `dir`: the cache lives in memory only.
  PipelineCache(VkDevice device, const VkPhysicalDeviceProperties& properties,
                const std::filesystem::path& dir);
  PipelineCache(const PipelineCache&) = delete;
  PipelineCache& operator=(const PipelineCache&) = delete;
  // Saves (a temporary file of its own name, fsync, rename: a crash or a concurrent run never
  // leaves half a file); a failure to save is logged, not thrown.
  ~PipelineCache();

  [[nodiscard]] VkPipelineCache handle() const { return cache_.get(); }
  // The file (empty: memory only, or the path was not a regular file).
  [[nodiscard]] const std::filesystem::path& file() const { return file_; }
  // Bytes of cache data handed to the driver at start (0: started empty).
  [[nodiscard]] std::size_t loadedBytes() const { return loadedBytes_; }
  void save() const;

 private:
  std::string load(const VkPhysicalDeviceProperties& properties);

  VkDevice device_;
  std::filesystem::path file_;
  std::size_t loadedBytes_ = 0;
  UniquePipelineCache cache_;
};

}  // namespace fxt::vk
