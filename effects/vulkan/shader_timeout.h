// Time limits on the shader work that cannot be cancelled: a glslang compile, a
// vkCreateComputePipelines call and the wait for a submission. A call still running at its limit
// leaves nothing safe to do: the stuck thread is inside glslang or the driver, so no Vulkan object
// it may use can be destroyed, and not even static destructors may run under it. fxtruth then
// prints the error and ends at once with exit code 2 (endForStuckCall): the one place where
// library code ends the process.
#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

namespace fxt::vk {

inline constexpr const char* kShaderTimeoutVariable = "FXTRUTH_SHADER_TIMEOUT_S";
// Far beyond what a correct shader needs (compiles and pipelines take well under a second on
// lavapipe, a 640x360 run of every pass under two), and short enough that a gate on an edited
// shader fails in a minute rather than hanging.
inline constexpr double kDefaultShaderTimeoutSeconds = 60.0;

using Seconds = std::chrono::duration<double>;

// `configured` when set, else $FXTRUTH_SHADER_TIMEOUT_S when set, else 60 s. Throws fxt::Error
// naming where the value came from unless it is a number of seconds in (0, 1e6].
[[nodiscard]] Seconds shaderTimeout(std::optional<double> configured = std::nullopt);

// Prints "fxtruth: error: <message>" to stderr, flushes what was printed before, and ends the
// process with exit code 2 without unwinding the stack or running destructors (std::_Exit).
[[noreturn]] void endForStuckCall(const std::string& message);

// Watches the call made while it lives, from a thread of its own: if the watchdog is still
// alive after `limit`, the process ends with "<what> did not finish within N s ...".
class Watchdog {
 public:
  Watchdog(Seconds limit, std::string what);
  Watchdog(const Watchdog&) = delete;
  Watchdog& operator=(const Watchdog&) = delete;
  ~Watchdog();  // the call returned in time: stops watching

 private:
  std::mutex mutex_;
  std::condition_variable done_;
  bool finished_ = false;
  std::thread thread_;
};

// "<what> did not finish within 1.5 s (FXTRUTH_SHADER_TIMEOUT_S; default 60 s)": the message both
// the watchdog and a submission's timed-out wait end the process with.
[[nodiscard]] std::string timeoutMessage(const std::string& what, Seconds limit);

}  // namespace fxt::vk
