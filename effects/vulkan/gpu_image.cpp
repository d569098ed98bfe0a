#include "effects/vulkan/gpu_image.h"

#include "core/error.h"
#include "effects/vulkan/vk_result.h"
#include "effects/vulkan/vk_struct.h"
#include "effects/vulkan/vulkan_context.h"

namespace fxt::vk {

std::size_t texelBytes(VkFormat format) {
  switch (format) {
    case VK_FORMAT_R32_SFLOAT:
      return 4;
    case VK_FORMAT_R32G32_SFLOAT:
      return 8;
    case VK_FORMAT_R32G32B32A32_SFLOAT:
      return 16;
    default:
      break;
  }
  FXT_CHECK_MSG(false, "texelBytes: VkFormat {} is not one fxtruth uses", static_cast<int>(format));
  return 0;
}

GpuImage::GpuImage(const VulkanContext& context, int width, int height, VkFormat format,
                   std::string_view name)
    : width_(width), height_(height), format_(format) {
  if (width < 1 || height < 1) throw makeError("{}: {}x{} texels is empty", name, width, height);
  const auto maxSide = context.limits().maxImageDimension2D;
  if (static_cast<std::uint32_t>(width) > maxSide || static_cast<std::uint32_t>(height) > maxSide) {
    throw makeError(
        "{}: {}x{} texels, more than the Vulkan device {} allows (maxImageDimension2D {} per "
        "side)",
        name, width, height, context.info().name, maxSide);
  }
  // Before the image exists: the driver (and the validation layer) may refuse to create one
  // this large at all.
  const VkDeviceSize bytes = static_cast<VkDeviceSize>(width) * static_cast<VkDeviceSize>(height) *
                             texelBytes(format);
  if (bytes > context.maxAllocationBytes()) {
    throw makeError(
        "{}: {}x{} texels need {} bytes, more than the Vulkan device {} allocates at once "
        "(maxMemoryAllocationSize {})",
        name, width, height, bytes, context.info().name, context.maxAllocationBytes());
  }
  if (!context.supportsStorageImage(format)) {
    throw makeError("Vulkan device {} cannot use VkFormat {} as a storage image",
                    context.info().name, static_cast<int>(format));
  }
  const VkDevice device = context.device();
  auto info = vkStruct<VkImageCreateInfo>(VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO);
  info.imageType = VK_IMAGE_TYPE_2D;
  info.format = format;
  info.extent = {static_cast<std::uint32_t>(width), static_cast<std::uint32_t>(height), 1};
  info.mipLevels = 1;
  info.arrayLayers = 1;
  info.samples = VK_SAMPLE_COUNT_1_BIT;
  info.tiling = VK_IMAGE_TILING_OPTIMAL;
  info.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT |
               VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  VkImage image = VK_NULL_HANDLE;
  FXT_VK_CHECK(vkCreateImage(device, &info, nullptr, &image));
  image_ = UniqueImage(device, image);

  VkMemoryRequirements requirements;
  vkGetImageMemoryRequirements(device, image, &requirements);
  if (requirements.size > context.maxAllocationBytes()) {
    throw makeError(
        "{}: {}x{} texels need {} bytes, more than the Vulkan device {} allocates at once "
        "(maxMemoryAllocationSize {})",
        name, width, height, requirements.size, context.info().name, context.maxAllocationBytes());
  }
  auto allocation = vkStruct<VkMemoryAllocateInfo>(VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO);
  allocation.allocationSize = requirements.size;
  allocation.memoryTypeIndex =
      context.findMemoryType(requirements.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
  VkDeviceMemory memory = VK_NULL_HANDLE;
  FXT_VK_CHECK(vkAllocateMemory(device, &allocation, nullptr, &memory));
  memory_ = UniqueDeviceMemory(device, memory);
  FXT_VK_CHECK(vkBindImageMemory(device, image, memory, 0));

  auto viewInfo = vkStruct<VkImageViewCreateInfo>(VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO);
  viewInfo.image = image;
  viewInfo.viewType = VK_IMAGE_VIEW_TYPE_2D;
  viewInfo.format = format;
  viewInfo.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  VkImageView view = VK_NULL_HANDLE;
  FXT_VK_CHECK(vkCreateImageView(device, &viewInfo, nullptr, &view));
  view_ = UniqueImageView(device, view);
}

std::size_t GpuImage::byteSize() const {
  return static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_) * texelBytes(format_);
}

}  // namespace fxt::vk
