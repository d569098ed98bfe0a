#include "groundtruth/embree_device.h"

#include <fmt/format.h>

#include "core/error.h"

namespace fxt {

namespace {
const char* errorName(RTCError code) {
  switch (code) {
    case RTC_ERROR_NONE: return "RTC_ERROR_NONE";
    case RTC_ERROR_UNKNOWN: return "RTC_ERROR_UNKNOWN";
    case RTC_ERROR_INVALID_ARGUMENT: return "RTC_ERROR_INVALID_ARGUMENT";
    case RTC_ERROR_INVALID_OPERATION: return "RTC_ERROR_INVALID_OPERATION";
    case RTC_ERROR_OUT_OF_MEMORY: return "RTC_ERROR_OUT_OF_MEMORY";
    case RTC_ERROR_UNSUPPORTED_CPU: return "RTC_ERROR_UNSUPPORTED_CPU";
    case RTC_ERROR_CANCELLED: return "RTC_ERROR_CANCELLED";
  }
  return "RTC_ERROR_?";
}
}  // namespace

EmbreeDevice::EmbreeDevice() {
  device_ = rtcNewDevice(nullptr);
  if (!device_) {
    throw makeError("Embree: cannot create a device ({})", errorName(rtcGetDeviceError(nullptr)));
  }
  // Registered first, so errors of every later call are seen.
  rtcSetDeviceErrorFunction(device_, &EmbreeDevice::onError, this);
}

EmbreeDevice::~EmbreeDevice() { rtcReleaseDevice(device_); }

void EmbreeDevice::onError(void* self, RTCError code, const char* message) {
  auto* device = static_cast<EmbreeDevice*>(self);
  std::lock_guard lock(device->mutex_);
  if (device->pendingError_.empty()) {
    device->pendingError_ = fmt::format("{}: {}", errorName(code), message ? message : "");
  }
}

void EmbreeDevice::check(const char* what) {
  std::lock_guard lock(mutex_);
  if (!pendingError_.empty()) {
    std::string message = std::move(pendingError_);
    pendingError_.clear();
    throw makeError("Embree failed while {}: {}", what, message);
  }
}

std::string EmbreeDevice::version() {
  return fmt::format("{}.{}.{}", RTC_VERSION_MAJOR, RTC_VERSION_MINOR, RTC_VERSION_PATCH);
}

}  // namespace fxt
