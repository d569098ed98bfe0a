#include "effects/vulkan/buffer_pool.h"

#include <algorithm>

namespace fxt::vk {

BufferPool::BufferPool(const VulkanContext& context, VkDeviceSize keepBytes)
    : context_(context), keepBytes_(keepBytes) {}

std::unique_ptr<GpuBuffer> BufferPool::take(VkDeviceSize bytes, VkBufferUsageFlags usage,
                                            BufferMemory memory) {
  {
    const std::lock_guard lock(mutex_);
    auto best = kept_.end();
    for (auto it = kept_.begin(); it != kept_.end(); ++it) {
      const GpuBuffer& b = **it;
      if (b.usage() != usage || b.memory() != memory || b.size() < bytes) continue;
      if (best == kept_.end() || b.size() < (*best)->size()) best = it;
    }
    if (best != kept_.end()) {
      auto buffer = std::move(*best);
      kept_.erase(best);
      return buffer;
    }
  }
  return std::make_unique<GpuBuffer>(context_, bytes, usage, memory);
}

void BufferPool::give(std::unique_ptr<GpuBuffer> buffer) {
  if (!buffer) return;
  const std::lock_guard lock(mutex_);
  VkDeviceSize kept = 0;
  for (const auto& b : kept_) kept += b->size();
  if (kept + buffer->size() > keepBytes_) return;  // freed here
  kept_.push_back(std::move(buffer));
}

VkDeviceSize BufferPool::keptBytes() const {
  const std::lock_guard lock(mutex_);
  VkDeviceSize kept = 0;
  for (const auto& b : kept_) kept += b->size();
  return kept;
}

}  // namespace fxt::vk
