// A VkBuffer with its own memory: device-local for what shaders read and write, or
// host-visible and mapped for staging the bytes that go up to the device and come back.
#pragma once

#include <cstddef>
#include <span>

#include "effects/vulkan/vk_handle.h"

namespace fxt::vk {

class VulkanContext;

enum class BufferMemory {
  DeviceLocal,  // for shaders; filled and read back through staging (CommandRecorder)
  Staging,      // host-visible, coherent, mapped for the buffer's lifetime
};

class GpuBuffer {
 public:
  GpuBuffer(const VulkanContext& context, VkDeviceSize bytes, VkBufferUsageFlags usage,
            BufferMemory memory);

  [[nodiscard]] VkBuffer handle() const { return buffer_.get(); }
  [[nodiscard]] VkDeviceSize size() const { return size_; }
  [[nodiscard]] VkBufferUsageFlags usage() const { return usage_; }
  [[nodiscard]] BufferMemory memory() const { return memoryKind_; }
  // The mapped bytes of a Staging buffer (a broken invariant for a DeviceLocal one).
  [[nodiscard]] std::span<std::byte> mapped() const;

 private:
  VkDeviceSize size_;
  VkBufferUsageFlags usage_;
  BufferMemory memoryKind_;
  UniqueBuffer buffer_;
  UniqueDeviceMemory memory_;  // freeing it also unmaps it
  void* mapped_ = nullptr;
};

}  // namespace fxt::vk
