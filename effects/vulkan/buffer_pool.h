// Buffers kept from one submission to the next: staging memory and the unwritten-texel fill are
// needed again by every run of an effect, and allocating them anew each time costs a page fault
// per 4 KiB. One thread at a time, like the context that owns it.
#pragma once

#include <memory>
#include <mutex>
#include <vector>

#include "effects/vulkan/gpu_buffer.h"

namespace fxt::vk {

class BufferPool {
 public:
  // Keeps at most `keepBytes` of returned buffers; beyond that they are freed.
  BufferPool(const VulkanContext& context, VkDeviceSize keepBytes);

  // A buffer of at least `bytes` with exactly `usage` and `memory`: a kept one when one fits,
  // else a new one. Its contents are whatever its last user left.
  [[nodiscard]] std::unique_ptr<GpuBuffer> take(VkDeviceSize bytes, VkBufferUsageFlags usage,
                                                BufferMemory memory);
  // Back to the pool; the device must be done with it.
  void give(std::unique_ptr<GpuBuffer> buffer);

  [[nodiscard]] VkDeviceSize keptBytes() const;

 private:
  const VulkanContext& context_;
  VkDeviceSize keepBytes_;
  mutable std::mutex mutex_;
  std::vector<std::unique_ptr<GpuBuffer>> kept_;
};

}  // namespace fxt::vk
