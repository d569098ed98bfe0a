// A 2D storage image (optimal tiling, device-local, with its view) that compute shaders read
// and write with imageLoad/imageStore. Its layout is tracked so that CommandRecorder can issue
// the right transitions.
#pragma once

#include <cstddef>
#include <string_view>

#include "effects/vulkan/vk_handle.h"

namespace fxt::vk {

class VulkanContext;

// Bytes per texel of the formats fxtruth uses (32-bit float, 1, 2 or 4 channels).
[[nodiscard]] std::size_t texelBytes(VkFormat format);

class GpuImage {
 public:
  // Throws fxt::Error, naming the image by `name`, when a side is 0 or over the device's
  // maxImageDimension2D, when it needs more memory than one allocation may have
  // (maxMemoryAllocationSize), or when the device cannot use `format` as a storage image.
  GpuImage(const VulkanContext& context, int width, int height, VkFormat format,
           std::string_view name = "image");

  [[nodiscard]] VkImage handle() const { return image_.get(); }
  [[nodiscard]] VkImageView view() const { return view_.get(); }
  [[nodiscard]] VkFormat format() const { return format_; }
  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }
  [[nodiscard]] std::size_t byteSize() const;

  // The layout the image is in after the commands recorded so far.
  [[nodiscard]] VkImageLayout layout() const { return layout_; }
  void setLayout(VkImageLayout layout) { layout_ = layout; }

 private:
  int width_;
  int height_;
  VkFormat format_;
  VkImageLayout layout_ = VK_IMAGE_LAYOUT_UNDEFINED;
  UniqueImage image_;
  UniqueDeviceMemory memory_;
  UniqueImageView view_;
};

}  // namespace fxt::vk
