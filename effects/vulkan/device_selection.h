// Which Vulkan device fxtruth runs on: Mesa's lavapipe unless told otherwise, any other by index
// or by name. Pure policy over device descriptions, so it is testable without a driver.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace fxt::vk {

// The Debian package that provides lavapipe, named in every "no device" error.
inline constexpr const char* kLavapipePackage = "mesa-vulkan-drivers";

struct DeviceInfo {
  int index = -1;                // in vkEnumeratePhysicalDevices order
  std::string name;              // "llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string driverName;        // "llvmpipe"
  std::string driverInfo;        // "Mesa 22.3.6 (LLVM 15.0.6)"
  std::uint32_t apiVersion = 0;  // VK_MAKE_API_VERSION
  VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
  VkDriverId driverId = VK_DRIVER_ID_MAX_ENUM;
  double timestampPeriodNs = 0.0;        // ns per timestamp tick
  std::uint32_t timestampValidBits = 0;  // of its compute queue; 0: no timestamps
  std::vector<std::string> unsuitable;   // why fxtruth cannot run on it; empty: it can

  [[nodiscard]] bool isLavapipe() const;
  [[nodiscard]] bool usable() const { return unsuitable.empty(); }
  // "llvmpipe (LLVM 15.0.6, 256 bits) [cpu; llvmpipe Mesa 22.3.6 (LLVM 15.0.6); Vulkan 1.3.230]",
  // for logs and the metadata of every result.
  [[nodiscard]] std::string describe() const;
};

// `selector` empty: lavapipe. All digits: the device of that index. Otherwise the first device
// whose name contains `selector`, ignoring case. The chosen device must be usable. Throws
// fxt::Error listing every device, its index and why it was not taken.
const DeviceInfo& selectDevice(const std::vector<DeviceInfo>& devices, std::string_view selector);

[[nodiscard]] const char* deviceTypeName(VkPhysicalDeviceType type);

}  // namespace fxt::vk
