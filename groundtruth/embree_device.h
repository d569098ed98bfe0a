// RAII owner of the Embree device. Errors Embree reports through its callback are collected and
// turned into fxt::Error by check(), so no Embree failure passes silently.
#pragma once

#include <embree3/rtcore.h>

#include <mutex>
#include <string>

namespace fxt {

class EmbreeDevice {
 public:
  EmbreeDevice();
  ~EmbreeDevice();
  EmbreeDevice(const EmbreeDevice&) = delete;
  EmbreeDevice& operator=(const EmbreeDevice&) = delete;

  [[nodiscard]] RTCDevice handle() const { return device_; }
  // Throws fxt::Error with the first error Embree reported since the last check, if any.
  void check(const char* what);
  [[nodiscard]] static std::string version();  // "3.13.5"

 private:
  static void onError(void* self, RTCError code, const char* message);

  RTCDevice device_ = nullptr;
  std::mutex mutex_;
  std::string pendingError_;
};

}  // namespace fxt
