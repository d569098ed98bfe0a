#include "effects/vulkan/vulkan_context.h"

#include <spdlog/spdlog.h>

#include <cstdlib>
#include <cstring>
#include <string_view>

#include "core/error.h"
#include "effects/vulkan/vk_result.h"
#include "effects/vulkan/vk_struct.h"

namespace fxt::vk {

namespace {

// What the buffer pool keeps between runs: the staging and fill buffers of a few runs at
// 1920x1080, and all of them at the sizes fxtruth usually runs.
constexpr VkDeviceSize kKeptBufferBytes = 256ull << 20;

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";
constexpr std::uint32_t kRequiredApi = VK_API_VERSION_1_3;

bool layerInstalled(const char* name) {
  std::uint32_t count = 0;
  FXT_VK_CHECK(vkEnumerateInstanceLayerProperties(&count, nullptr));
  std::vector<VkLayerProperties> layers(count);
  FXT_VK_CHECK(vkEnumerateInstanceLayerProperties(&count, layers.data()));
  for (const auto& l : layers) {
    if (std::strcmp(l.layerName, name) == 0) return true;
  }
  return false;
}

bool validationWanted(Validation v) {
  if (v != Validation::Auto) return v == Validation::On;
  if (const char* env = std::getenv("FXTRUTH_VULKAN_VALIDATION"); env && *env) {
    return std::string_view(env) != "0";
  }
  // On in debug builds. Not tied to NDEBUG: the release preset keeps assert() on, and the
  // layer cost a release run a tenth of its time (the test preset turns it on instead).
  return FXTRUTH_VALIDATION_BY_DEFAULT != 0;
}

VKAPI_ATTR VkBool32 VKAPI_CALL onValidationMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                   VkDebugUtilsMessageTypeFlagsEXT,
                                                   const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                   void* user) {
  if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) {
    ++static_cast<VulkanContext::Messages*>(user)->errors;
    spdlog::error("vulkan validation: {}", data->pMessage);
  } else if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) {
    spdlog::warn("vulkan validation: {}", data->pMessage);
  }
  return VK_FALSE;  // the call that triggered the message goes on
}

VkDebugUtilsMessengerCreateInfoEXT messengerInfo(VulkanContext::Messages* messages) {
  auto info = vkStruct<VkDebugUtilsMessengerCreateInfoEXT>(
      VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT);
  info.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                         VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  info.messageType =
      VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT;
  info.pfnUserCallback = onValidationMessage;
  info.pUserData = messages;
  return info;
}

// Without a driver the loader fails here; say what to install instead of a bare VkResult.
VkInstance createInstance(bool validation, VulkanContext::Messages* messages) {
  auto app = vkStruct<VkApplicationInfo>(VK_STRUCTURE_TYPE_APPLICATION_INFO);
  app.pApplicationName = "fxtruth";
  app.applicationVersion = VK_MAKE_API_VERSION(0, 0, 1, 0);
  app.pEngineName = "fxtruth";
  app.apiVersion = kRequiredApi;

  std::vector<const char*> layers;
  std::vector<const char*> extensions;
  const auto debugInfo = messengerInfo(messages);
  auto info = vkStruct<VkInstanceCreateInfo>(VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO);
  if (validation) {
    layers.push_back(kValidationLayer);
    extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    info.pNext = &debugInfo;  // also reports problems of vkCreateInstance itself
  }
  info.pApplicationInfo = &app;
  info.enabledLayerCount = static_cast<std::uint32_t>(layers.size());
  info.ppEnabledLayerNames = layers.data();
  info.enabledExtensionCount = static_cast<std::uint32_t>(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();

  VkInstance instance = VK_NULL_HANDLE;
  const VkResult r = vkCreateInstance(&info, nullptr, &instance);
  if (r == VK_ERROR_INCOMPATIBLE_DRIVER || r == VK_ERROR_INITIALIZATION_FAILED) {
    throw makeError(
        "no Vulkan driver found (vkCreateInstance: {}): fxtruth runs its shaders on "
        "Mesa's lavapipe (CPU) driver; install the Debian package {}",
        resultName(r), kLavapipePackage);
  }
  check(r, "vkCreateInstance");
  return instance;
}

struct QueueChoice {
  std::uint32_t family = 0;
  std::uint32_t timestampValidBits = 0;
  bool found = false;
};

// A compute queue, preferring one that can write timestamps.
QueueChoice chooseComputeQueue(VkPhysicalDevice physical) {
  std::uint32_t count = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(physical, &count, nullptr);
  std::vector<VkQueueFamilyProperties> families(count);
  vkGetPhysicalDeviceQueueFamilyProperties(physical, &count, families.data());
  QueueChoice choice;
  for (std::uint32_t i = 0; i < count; ++i) {
    if (!(families[i].queueFlags & VK_QUEUE_COMPUTE_BIT)) continue;
    if (!choice.found || (choice.timestampValidBits == 0 && families[i].timestampValidBits > 0)) {
      choice = {i, families[i].timestampValidBits, true};
    }
  }
  return choice;
}

DeviceInfo describe(VkPhysicalDevice physical, int index) {
  auto driver = vkStruct<VkPhysicalDeviceDriverProperties>(
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES);
  auto properties =
      vkStruct<VkPhysicalDeviceProperties2>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2);
  properties.pNext = &driver;
  vkGetPhysicalDeviceProperties2(physical, &properties);
  auto features13 = vkStruct<VkPhysicalDeviceVulkan13Features>(
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES);
  auto features = vkStruct<VkPhysicalDeviceFeatures2>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2);
  features.pNext = &features13;
  const auto& p = properties.properties;
  DeviceInfo info;
  info.index = index;
  info.name = p.deviceName;
  info.driverName = driver.driverName;
  info.driverInfo = driver.driverInfo;
  info.apiVersion = p.apiVersion;
  info.type = p.deviceType;
  info.driverId = driver.driverID;
  info.timestampPeriodNs = static_cast<double>(p.limits.timestampPeriod);
  if (p.apiVersion < kRequiredApi) {
    info.unsuitable.push_back("Vulkan 1.3 required");
    return info;  // the 1.3 feature query below is not defined for it
  }
  vkGetPhysicalDeviceFeatures2(physical, &features);
  const QueueChoice queue = chooseComputeQueue(physical);
  info.timestampValidBits = queue.timestampValidBits;
  if (!queue.found) info.unsuitable.push_back("no compute queue");
  if (!features13.synchronization2) info.unsuitable.push_back("no synchronization2");
  // glslang's SPIR-V 1.6 declares workgroup sizes with LocalSizeId, which needs maintenance4.
  if (!features13.maintenance4) info.unsuitable.push_back("no maintenance4");
  if (!features.features.shaderStorageImageExtendedFormats) {
    info.unsuitable.push_back("no shaderStorageImageExtendedFormats (rg32f storage images)");
  }
  return info;
}

std::vector<VkPhysicalDevice> physicalDevices(VkInstance instance) {
  std::uint32_t count = 0;
  FXT_VK_CHECK(vkEnumeratePhysicalDevices(instance, &count, nullptr));
  std::vector<VkPhysicalDevice> devices(count);
  FXT_VK_CHECK(vkEnumeratePhysicalDevices(instance, &count, devices.data()));
  return devices;
}

}  // namespace

VulkanContext::VulkanContext(const VulkanOptions& options)
    : shaderTimeout_(vk::shaderTimeout(options.shaderTimeoutSeconds)) {
  validation_ = validationWanted(options.validation);
  if (validation_ && !layerInstalled(kValidationLayer)) {
    if (options.validation == Validation::On) {
      throw makeError(
          "Vulkan validation requested but {} is not installed (Debian package "
          "vulkan-validationlayers)",
          kValidationLayer);
    }
    spdlog::debug("{} is not installed: running without validation", kValidationLayer);
    validation_ = false;
  }
  instance_ = UniqueInstance(createInstance(validation_, messages_.get()));
  if (validation_) {
    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_.get(), "vkCreateDebugUtilsMessengerEXT"));
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_.get(), "vkDestroyDebugUtilsMessengerEXT"));
    FXT_CHECK(create && destroy);
    const auto info = messengerInfo(messages_.get());
    VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
    FXT_VK_CHECK(create(instance_.get(), &info, nullptr, &messenger));
    messenger_ = UniqueDebugMessenger(instance_.get(), messenger, destroy);
  }

  const auto devices = physicalDevices(instance_.get());
  std::vector<DeviceInfo> infos;
  for (std::size_t i = 0; i < devices.size(); ++i)
    infos.push_back(describe(devices[i], static_cast<int>(i)));
  info_ = selectDevice(infos, options.device);
  physical_ = devices[static_cast<std::size_t>(info_.index)];
  queueFamily_ = chooseComputeQueue(physical_).family;
  auto maintenance3 = vkStruct<VkPhysicalDeviceMaintenance3Properties>(
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_3_PROPERTIES);
  auto properties2 =
      vkStruct<VkPhysicalDeviceProperties2>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2);
  properties2.pNext = &maintenance3;
  vkGetPhysicalDeviceProperties2(physical_, &properties2);
  const VkPhysicalDeviceProperties& properties = properties2.properties;
  limits_ = properties.limits;
  maxAllocationBytes_ = maintenance3.maxMemoryAllocationSize;
  vkGetPhysicalDeviceMemoryProperties(physical_, &memory_);

  const float priority = 1.0f;
  auto queueInfo = vkStruct<VkDeviceQueueCreateInfo>(VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO);
  queueInfo.queueFamilyIndex = queueFamily_;
  queueInfo.queueCount = 1;
  queueInfo.pQueuePriorities = &priority;
  auto features13 = vkStruct<VkPhysicalDeviceVulkan13Features>(
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES);
  features13.synchronization2 = VK_TRUE;  // vkCmdPipelineBarrier2, vkCmdWriteTimestamp2
  features13.maintenance4 = VK_TRUE;      // LocalSizeId in SPIR-V 1.6
  auto features = vkStruct<VkPhysicalDeviceFeatures2>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2);
  features.pNext = &features13;
  features.features.shaderStorageImageExtendedFormats = VK_TRUE;
  auto deviceInfo = vkStruct<VkDeviceCreateInfo>(VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO);
  deviceInfo.pNext = &features;
  deviceInfo.queueCreateInfoCount = 1;
  deviceInfo.pQueueCreateInfos = &queueInfo;
  VkDevice device = VK_NULL_HANDLE;
  FXT_VK_CHECK(vkCreateDevice(physical_, &deviceInfo, nullptr, &device));
  device_ = UniqueDevice(device);
  vkGetDeviceQueue(device, queueFamily_, 0, &queue_);

  auto poolInfo = vkStruct<VkCommandPoolCreateInfo>(VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO);
  poolInfo.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
  poolInfo.queueFamilyIndex = queueFamily_;
  VkCommandPool pool = VK_NULL_HANDLE;
  FXT_VK_CHECK(vkCreateCommandPool(device, &poolInfo, nullptr, &pool));
  commandPool_ = UniqueCommandPool(device, pool);
  pipelineCache_ = std::make_unique<PipelineCache>(device, properties, options.pipelineCacheDir);
  buffers_ = std::make_unique<BufferPool>(*this, kKeptBufferBytes);
  spdlog::debug("vulkan: {} (validation {})", info_.describe(), validation_ ? "on" : "off");
}

VulkanContext::~VulkanContext() {
  // Nothing may still run on the device while its objects are destroyed.
  if (device_.get() != VK_NULL_HANDLE) vkDeviceWaitIdle(device_.get());
  spdlog::debug("vulkan: {} pipelines made, {} more shared", pipelines_->made(), pipelines_->found());
  pipelines_.reset();
  buffers_.reset();
  pipelineCache_.reset();
  commandPool_.reset();
}

std::uint32_t VulkanContext::findMemoryType(std::uint32_t typeBits,
                                            VkMemoryPropertyFlags required) const {
  for (std::uint32_t i = 0; i < memory_.memoryTypeCount; ++i) {
    if ((typeBits & (1u << i)) && (memory_.memoryTypes[i].propertyFlags & required) == required) {
      return i;
    }
  }
  throw makeError("Vulkan device {}: no memory type with properties 0x{:x} among types 0x{:x}",
                  info_.name, required, typeBits);
}

bool VulkanContext::supportsStorageImage(VkFormat format) const {
  VkFormatProperties properties;
  vkGetPhysicalDeviceFormatProperties(physical_, format, &properties);
  constexpr VkFormatFeatureFlags kNeeded = VK_FORMAT_FEATURE_STORAGE_IMAGE_BIT |
                                           VK_FORMAT_FEATURE_TRANSFER_SRC_BIT |
                                           VK_FORMAT_FEATURE_TRANSFER_DST_BIT;
  return (properties.optimalTilingFeatures & kNeeded) == kNeeded;
}

UniqueCommandBuffer VulkanContext::allocateCommandBuffer() const {
  auto info = vkStruct<VkCommandBufferAllocateInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO);
  info.commandPool = commandPool_.get();
  info.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  info.commandBufferCount = 1;
  VkCommandBuffer buffer = VK_NULL_HANDLE;
  FXT_VK_CHECK(vkAllocateCommandBuffers(device_.get(), &info, &buffer));
  return {device_.get(), commandPool_.get(), buffer};
}

void VulkanContext::submitAndWait(VkCommandBuffer commands,
                                  const std::function<std::string()>& describeStuck) const {
  auto fenceInfo = vkStruct<VkFenceCreateInfo>(VK_STRUCTURE_TYPE_FENCE_CREATE_INFO);
  VkFence fence = VK_NULL_HANDLE;
  FXT_VK_CHECK(vkCreateFence(device_.get(), &fenceInfo, nullptr, &fence));
  const UniqueFence owned(device_.get(), fence);
  auto commandInfo =
      vkStruct<VkCommandBufferSubmitInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO);
  commandInfo.commandBuffer = commands;
  auto submit = vkStruct<VkSubmitInfo2>(VK_STRUCTURE_TYPE_SUBMIT_INFO_2);
  submit.commandBufferInfoCount = 1;
  submit.pCommandBufferInfos = &commandInfo;
  FXT_VK_CHECK(vkQueueSubmit2(queue_, 1, &submit, fence));
  const auto timeoutNs = static_cast<std::uint64_t>(shaderTimeout_.count() * 1e9);
  const VkResult r = vkWaitForFences(device_.get(), 1, &fence, VK_TRUE, timeoutNs);
  if (r == VK_TIMEOUT) {
    const std::string what = describeStuck ? describeStuck() : "a submission";
    endForStuckCall(timeoutMessage(what, shaderTimeout_));
  }
  check(r, "vkWaitForFences");
}

}  // namespace fxt::vk
