// RAII for Vulkan handles owned by a VkDevice: move-only, destroyed with their vkDestroy* call
// when they go out of scope, so no error path can leak one.
#pragma once

#include <vulkan/vulkan.h>

#include <utility>

namespace fxt::vk {

template <typename Handle, void (*Destroy)(VkDevice, Handle, const VkAllocationCallbacks*)>
class DeviceHandle {
 public:
  DeviceHandle() = default;
  DeviceHandle(VkDevice device, Handle handle) : device_(device), handle_(handle) {}
  DeviceHandle(const DeviceHandle&) = delete;
  DeviceHandle& operator=(const DeviceHandle&) = delete;
  DeviceHandle(DeviceHandle&& other) noexcept
      : device_(other.device_), handle_(std::exchange(other.handle_, VK_NULL_HANDLE)) {}
  DeviceHandle& operator=(DeviceHandle&& other) noexcept {
    if (this != &other) {
      reset();
      device_ = other.device_;
      handle_ = std::exchange(other.handle_, VK_NULL_HANDLE);
    }
    return *this;
  }
  ~DeviceHandle() { reset(); }

  void reset() {
    if (handle_ != VK_NULL_HANDLE) Destroy(device_, handle_, nullptr);
    handle_ = VK_NULL_HANDLE;
  }
  [[nodiscard]] Handle get() const { return handle_; }
  [[nodiscard]] explicit operator bool() const { return handle_ != VK_NULL_HANDLE; }

 private:
  VkDevice device_ = VK_NULL_HANDLE;
  Handle handle_ = VK_NULL_HANDLE;
};

using UniqueBuffer = DeviceHandle<VkBuffer, vkDestroyBuffer>;
using UniqueCommandPool = DeviceHandle<VkCommandPool, vkDestroyCommandPool>;
using UniqueDescriptorPool = DeviceHandle<VkDescriptorPool, vkDestroyDescriptorPool>;
using UniqueDescriptorSetLayout = DeviceHandle<VkDescriptorSetLayout, vkDestroyDescriptorSetLayout>;
using UniqueDeviceMemory = DeviceHandle<VkDeviceMemory, vkFreeMemory>;
using UniqueEvent = DeviceHandle<VkEvent, vkDestroyEvent>;
using UniqueFence = DeviceHandle<VkFence, vkDestroyFence>;
using UniqueImage = DeviceHandle<VkImage, vkDestroyImage>;
using UniqueImageView = DeviceHandle<VkImageView, vkDestroyImageView>;
using UniquePipeline = DeviceHandle<VkPipeline, vkDestroyPipeline>;
using UniquePipelineCache = DeviceHandle<VkPipelineCache, vkDestroyPipelineCache>;
using UniquePipelineLayout = DeviceHandle<VkPipelineLayout, vkDestroyPipelineLayout>;
using UniqueQueryPool = DeviceHandle<VkQueryPool, vkDestroyQueryPool>;
using UniqueShaderModule = DeviceHandle<VkShaderModule, vkDestroyShaderModule>;

}  // namespace fxt::vk

namespace fxt::vk {

// The instance and the device own everything else, so they get classes of their own.
class UniqueInstance {
 public:
  UniqueInstance() = default;
  explicit UniqueInstance(VkInstance instance) : instance_(instance) {}
  UniqueInstance(const UniqueInstance&) = delete;
  UniqueInstance& operator=(const UniqueInstance&) = delete;
  UniqueInstance& operator=(UniqueInstance&& other) noexcept {
    std::swap(instance_, other.instance_);
    return *this;
  }
  ~UniqueInstance() {
    if (instance_ != VK_NULL_HANDLE) vkDestroyInstance(instance_, nullptr);
  }
  [[nodiscard]] VkInstance get() const { return instance_; }

 private:
  VkInstance instance_ = VK_NULL_HANDLE;
};

class UniqueDevice {
 public:
  UniqueDevice() = default;
  explicit UniqueDevice(VkDevice device) : device_(device) {}
  UniqueDevice(const UniqueDevice&) = delete;
  UniqueDevice& operator=(const UniqueDevice&) = delete;
  UniqueDevice& operator=(UniqueDevice&& other) noexcept {
    std::swap(device_, other.device_);
    return *this;
  }
  ~UniqueDevice() {
    if (device_ != VK_NULL_HANDLE) vkDestroyDevice(device_, nullptr);
  }
  [[nodiscard]] VkDevice get() const { return device_; }

 private:
  VkDevice device_ = VK_NULL_HANDLE;
};

// A command buffer goes back to the pool it came from.
class UniqueCommandBuffer {
 public:
  UniqueCommandBuffer(VkDevice device, VkCommandPool pool, VkCommandBuffer buffer)
      : device_(device), pool_(pool), buffer_(buffer) {}
  UniqueCommandBuffer(const UniqueCommandBuffer&) = delete;
  UniqueCommandBuffer& operator=(const UniqueCommandBuffer&) = delete;
  ~UniqueCommandBuffer() {
    if (buffer_ != VK_NULL_HANDLE) vkFreeCommandBuffers(device_, pool_, 1, &buffer_);
  }
  [[nodiscard]] VkCommandBuffer get() const { return buffer_; }

 private:
  VkDevice device_;
  VkCommandPool pool_;
  VkCommandBuffer buffer_;
};

}  // namespace fxt::vk

namespace fxt::vk {

// The validation layer's messenger, destroyed through the entry point the instance gave us.
class UniqueDebugMessenger {
 public:
  UniqueDebugMessenger() = default;
  UniqueDebugMessenger(VkInstance instance, VkDebugUtilsMessengerEXT messenger,
                       PFN_vkDestroyDebugUtilsMessengerEXT destroy)
      : instance_(instance), messenger_(messenger), destroy_(destroy) {}
  UniqueDebugMessenger(const UniqueDebugMessenger&) = delete;
  UniqueDebugMessenger& operator=(const UniqueDebugMessenger&) = delete;
  UniqueDebugMessenger& operator=(UniqueDebugMessenger&& other) noexcept {
    std::swap(instance_, other.instance_);
    std::swap(messenger_, other.messenger_);
    std::swap(destroy_, other.destroy_);
    return *this;
  }
  ~UniqueDebugMessenger() {
    if (messenger_ != VK_NULL_HANDLE && destroy_) destroy_(instance_, messenger_, nullptr);
  }

 private:
  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  PFN_vkDestroyDebugUtilsMessengerEXT destroy_ = nullptr;
};

}  // namespace fxt::vk
