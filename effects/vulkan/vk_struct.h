// Vulkan's create-info structs start zeroed with their sType set, without tripping
// -Wmissing-field-initializers: auto info = vkStruct<VkBufferCreateInfo>(VK_STRUCTURE_TYPE_...).
#pragma once

#include <vulkan/vulkan.h>

namespace fxt::vk {

template <typename T>
[[nodiscard]] T vkStruct(VkStructureType type) {
  T info{};
  info.sType = type;
  return info;
}

}  // namespace fxt::vk
