// The headless Vulkan 1.3 compute device that runs fxtruth's effect shaders: instance (with the
// Khronos validation layer in debug builds when it is installed), the device choice (lavapipe
// unless told otherwise), one compute queue, a command pool and the pipeline cache on disk.
// One thread at a time: the command pool and queue are not shared.
#pragma once

#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "effects/vulkan/buffer_pool.h"
#include "effects/vulkan/device_selection.h"
#include "effects/vulkan/pipeline_cache.h"
#include "effects/vulkan/pipeline_memo.h"
#include "effects/vulkan/shader_timeout.h"
#include "effects/vulkan/vk_handle.h"

namespace fxt::vk {

enum class Validation {
  Auto,  // $FXTRUTH_VULKAN_VALIDATION (0 or 1) if set, else on in debug builds; only if installed
  Off,
  On,  // an error if the layer (Debian: vulkan-validationlayers) is missing
};

struct VulkanOptions {
  std::string device;  // "" (lavapipe), an index, or part of a device name: see selectDevice
  Validation validation = Validation::Auto;
  std::filesystem::path pipelineCacheDir = defaultPipelineCacheDir();  // empty: memory only
  // How long one pipeline creation or one submission may take (shader_timeout.h); unset:
  // $FXTRUTH_SHADER_TIMEOUT_S, else 60 s.
  std::optional<double> shaderTimeoutSeconds;
};

class VulkanContext {
 public:
  // Throws fxt::Error when there is no Vulkan driver or no device matches (the message lists the
  // devices and names the package that provides lavapipe).
  explicit VulkanContext(const VulkanOptions& options = {});
  VulkanContext(const VulkanContext&) = delete;
  VulkanContext& operator=(const VulkanContext&) = delete;
  ~VulkanContext();

  [[nodiscard]] VkDevice device() const { return device_.get(); }
  [[nodiscard]] VkPhysicalDevice physicalDevice() const { return physical_; }
  [[nodiscard]] VkQueue queue() const { return queue_; }
  [[nodiscard]] VkPipelineCache pipelineCache() const { return pipelineCache_->handle(); }
  [[nodiscard]] const PipelineCache& pipelineCacheFile() const { return *pipelineCache_; }
  [[nodiscard]] const DeviceInfo& info() const { return info_; }
  [[nodiscard]] const VkPhysicalDeviceLimits& limits() const { return limits_; }
  // The largest single allocation (Vulkan 1.1's maxMemoryAllocationSize).
  [[nodiscard]] VkDeviceSize maxAllocationBytes() const { return maxAllocationBytes_; }
  [[nodiscard]] Seconds shaderTimeout() const { return shaderTimeout_; }
  [[nodiscard]] bool validationEnabled() const { return validation_; }
  // Validation-layer errors reported so far (0 when validation is off).
  [[nodiscard]] int validationErrors() const { return messages_->errors.load(); }

  // A memory type with all of `required` among `typeBits`; throws fxt::Error if there is none.
  [[nodiscard]] std::uint32_t findMemoryType(std::uint32_t typeBits,
                                             VkMemoryPropertyFlags required) const;
  [[nodiscard]] bool supportsStorageImage(VkFormat format) const;

  [[nodiscard]] UniqueCommandBuffer allocateCommandBuffer() const;
  // Staging and fill buffers kept between submissions (a cache: logically const).
  [[nodiscard]] BufferPool& buffers() const { return *buffers_; }
  // The pipelines made so far, shared by every ComputePipeline of the same definition (a
  // cache: logically const).
  [[nodiscard]] PipelineMemo& pipelines() const { return *pipelines_; }
  // Submits one recorded command buffer and blocks until the device has finished it. If it has
  // not finished within the shader timeout, the process ends with exit code 2 and the message
  // "<describeStuck()> did not finish within N s": the device is still using every resource of
  // the submission, so none of them may be destroyed (shader_timeout.h).
  void submitAndWait(VkCommandBuffer commands,
                     const std::function<std::string()>& describeStuck = {}) const;

  // What the validation callback records, at an address that stays put for it.
  struct Messages {
    std::atomic<int> errors{0};
  };

 private:
  // Before the instance: vkDestroyInstance may still report through the callback.
  std::unique_ptr<Messages> messages_ = std::make_unique<Messages>();
  UniqueInstance instance_;
  UniqueDebugMessenger messenger_;
  bool validation_ = false;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  DeviceInfo info_;
  VkPhysicalDeviceLimits limits_{};
  VkDeviceSize maxAllocationBytes_ = 0;
  Seconds shaderTimeout_{};
  VkPhysicalDeviceMemoryProperties memory_{};
  std::uint32_t queueFamily_ = 0;
  UniqueDevice device_;
  VkQueue queue_ = VK_NULL_HANDLE;
  UniqueCommandPool commandPool_;
  std::unique_ptr<PipelineCache> pipelineCache_;
  std::unique_ptr<BufferPool> buffers_;
  std::unique_ptr<PipelineMemo> pipelines_ = std::make_unique<PipelineMemo>();
};

}  // namespace fxt::vk
