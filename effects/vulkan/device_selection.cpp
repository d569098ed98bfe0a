#include "effects/vulkan/device_selection.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>

#include "core/error.h"

namespace fxt::vk {

namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

bool allDigits(std::string_view s) {
  return !s.empty() &&
         std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
}

std::string listing(const std::vector<DeviceInfo>& devices) {
  std::string out;
  for (const auto& d : devices) {
    out += fmt::format("\n  [{}] {}", d.index, d.describe());
    if (!d.usable()) out += fmt::format(": unusable ({})", fmt::join(d.unsuitable, "; "));
  }
  return out;
}

const DeviceInfo& requireUsable(const DeviceInfo& d, const std::vector<DeviceInfo>& devices) {
  if (!d.usable()) {
    throw makeError("Vulkan device [{}] {} cannot run fxtruth's shaders: {}. Devices:{}", d.index,
                    d.name, fmt::join(d.unsuitable, "; "), listing(devices));
  }
  return d;
}

}  // namespace

bool DeviceInfo::isLavapipe() const {
  // The driver id is authoritative; the name check covers drivers that do not report one.
  return driverId == VK_DRIVER_ID_MESA_LLVMPIPE ||
         lower(name).find("llvmpipe") != std::string::npos;
}

std::string DeviceInfo::describe() const {
  return fmt::format("{} [{}; {} {}; Vulkan {}.{}.{}]", name, deviceTypeName(type), driverName,
                     driverInfo, VK_API_VERSION_MAJOR(apiVersion), VK_API_VERSION_MINOR(apiVersion),
                     VK_API_VERSION_PATCH(apiVersion));
}

const DeviceInfo& selectDevice(const std::vector<DeviceInfo>& devices, std::string_view selector) {
  if (devices.empty()) {
    throw makeError(
        "no Vulkan device found: fxtruth runs its shaders on Mesa's lavapipe (CPU) "
        "driver; install the Debian package {} (and libvulkan1)",
        kLavapipePackage);
  }
  if (selector.empty()) {
    for (const auto& d : devices) {
      if (d.isLavapipe()) return requireUsable(d, devices);
    }
    throw makeError(
        "no lavapipe Vulkan device (install the Debian package {}), or choose another "
        "device with --device INDEX|NAME. Devices:{}",
        kLavapipePackage, listing(devices));
  }
  if (allDigits(selector)) {
    int index = -1;
    std::from_chars(selector.data(), selector.data() + selector.size(), index);  // -1 on overflow
    for (const auto& d : devices) {
      if (d.index == index) return requireUsable(d, devices);
    }
    throw makeError("--device {}: no Vulkan device has that index. Devices:{}", selector,
                    listing(devices));
  }
  const std::string wanted = lower(selector);
  for (const auto& d : devices) {
    if (lower(d.name).find(wanted) != std::string::npos) return requireUsable(d, devices);
  }
  throw makeError("--device '{}': no Vulkan device name contains it. Devices:{}", selector,
                  listing(devices));
}

const char* deviceTypeName(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
      return "integrated gpu";
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
      return "discrete gpu";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
      return "virtual gpu";
    case VK_PHYSICAL_DEVICE_TYPE_CPU:
      return "cpu";
    default:
      return "other";
  }
}

}  // namespace fxt::vk
