#include "effects/vulkan/gpu_buffer.h"

#include "core/error.h"
#include "effects/vulkan/vk_result.h"
#include "effects/vulkan/vk_struct.h"
#include "effects/vulkan/vulkan_context.h"

namespace fxt::vk {

GpuBuffer::GpuBuffer(const VulkanContext& context, VkDeviceSize bytes, VkBufferUsageFlags usage,
                     BufferMemory memory)
    : size_(bytes), usage_(usage), memoryKind_(memory) {
  FXT_CHECK_MSG(bytes > 0, "empty GpuBuffer");
  const VkDevice device = context.device();
  auto info = vkStruct<VkBufferCreateInfo>(VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO);
  info.size = bytes;
  info.usage = usage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  VkBuffer buffer = VK_NULL_HANDLE;
  FXT_VK_CHECK(vkCreateBuffer(device, &info, nullptr, &buffer));
  buffer_ = UniqueBuffer(device, buffer);

  VkMemoryRequirements requirements;
  vkGetBufferMemoryRequirements(device, buffer, &requirements);
  if (requirements.size > context.maxAllocationBytes()) {
    throw makeError(
        "buffer of {} bytes: more than the Vulkan device {} allocates at once "
        "(maxMemoryAllocationSize {})",
        bytes, context.info().name, context.maxAllocationBytes());
  }
  const VkMemoryPropertyFlags properties =
      memory == BufferMemory::Staging
          ? VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT
          : VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
  auto allocation = vkStruct<VkMemoryAllocateInfo>(VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO);
  allocation.allocationSize = requirements.size;
  allocation.memoryTypeIndex = context.findMemoryType(requirements.memoryTypeBits, properties);
  VkDeviceMemory deviceMemory = VK_NULL_HANDLE;
  FXT_VK_CHECK(vkAllocateMemory(device, &allocation, nullptr, &deviceMemory));
  memory_ = UniqueDeviceMemory(device, deviceMemory);
  FXT_VK_CHECK(vkBindBufferMemory(device, buffer, deviceMemory, 0));
  if (memory == BufferMemory::Staging) {
    FXT_VK_CHECK(vkMapMemory(device, deviceMemory, 0, VK_WHOLE_SIZE, 0, &mapped_));
  }
}

std::span<std::byte> GpuBuffer::mapped() const {
  FXT_CHECK_MSG(mapped_ != nullptr, "GpuBuffer::mapped() on a device-local buffer");
  return {static_cast<std::byte*>(mapped_), static_cast<std::size_t>(size_)};
}

}  // namespace fxt::vk
