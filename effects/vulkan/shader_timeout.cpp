#include "effects/vulkan/shader_timeout.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/error.h"

namespace fxt::vk {

namespace {

constexpr double kMaxTimeoutSeconds = 1e6;

double parseSeconds(const char* text) {
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(text, &end);
  const bool number = end != text && *end == '\0' && errno == 0;
  if (!number || !(value > 0.0) || value > kMaxTimeoutSeconds) {
    throw makeError("{}={}: expected a number of seconds in (0, {:g}]", kShaderTimeoutVariable,
                    text, kMaxTimeoutSeconds);
  }
  return value;
}

}  // namespace

Seconds shaderTimeout(std::optional<double> configured) {
  if (configured) {
    if (!(*configured > 0.0) || *configured > kMaxTimeoutSeconds) {
      throw makeError("shader timeout {} s: expected a number of seconds in (0, {:g}]", *configured,
                      kMaxTimeoutSeconds);
    }
    return Seconds(*configured);
  }
  if (const char* text = std::getenv(kShaderTimeoutVariable); text && *text) {
    return Seconds(parseSeconds(text));
  }
  return Seconds(kDefaultShaderTimeoutSeconds);
}

std::string timeoutMessage(const std::string& what, Seconds limit) {
  return fmt::format("{} did not finish within {:g} s ({}; default {:g} s)", what, limit.count(),
                     kShaderTimeoutVariable, kDefaultShaderTimeoutSeconds);
}

void endForStuckCall(const std::string& message) {
  // Nothing is unwound: every object the stuck call may touch stays as it is until the kernel
  // takes the process down.
  if (auto logger = spdlog::default_logger_raw()) logger->flush();
  std::fflush(stdout);
  std::fprintf(stderr, "fxtruth: error: %s\n", message.c_str());
  std::fflush(stderr);
  std::_Exit(2);
}

Watchdog::Watchdog(Seconds limit, std::string what) {
  thread_ = std::thread([this, limit, what = std::move(what)] {
    std::unique_lock lock(mutex_);
    if (!done_.wait_for(lock, limit, [this] { return finished_; })) {
      endForStuckCall(timeoutMessage(what, limit));
    }
  });
}

Watchdog::~Watchdog() {
  {
    const std::lock_guard lock(mutex_);
    finished_ = true;
  }
  done_.notify_one();
  thread_.join();
}

}  // namespace fxt::vk
