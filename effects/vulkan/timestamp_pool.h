// Device timestamps around each pass of a submission, converted to nanoseconds with the
// device's timestampPeriod. On lavapipe they are CPU time; the same code times a real GPU. Each
// pass's end also sets an event, which the host can read while the submission runs (query
// results cannot be: lavapipe waits for the queue), so that a submission that does not finish
// names the pass it is stuck in.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "effects/vulkan/vk_handle.h"

namespace fxt::vk {

class VulkanContext;

struct PassTime {
  std::string pass;
  double nanoseconds = 0.0;
};

class TimestampPool {
 public:
  TimestampPool(const VulkanContext& context, std::uint32_t maxPasses);

  // False when the compute queue has no timestamp bits: then nothing is recorded and results()
  // is empty.
  [[nodiscard]] bool supported() const { return validBits_ > 0; }

  // Record reset() before the first begin() of a command buffer; then begin/end around each pass.
  void reset(VkCommandBuffer commands);
  void begin(VkCommandBuffer commands, std::string pass);
  void end(VkCommandBuffer commands);

  // The passes in recording order; valid once the submission has finished.
  [[nodiscard]] std::vector<PassTime> results() const;
  // While the submission runs: the first pass whose end event the device has not set yet (the
  // one running, or the next to run); nullopt once all are done.
  [[nodiscard]] std::optional<std::string> unfinishedPass() const;

 private:
  VkDevice device_;
  std::uint32_t maxPasses_;
  std::uint32_t validBits_;
  double periodNs_;
  UniqueQueryPool pool_;
  std::vector<UniqueEvent> passEnds_;  // one per pass, in recording order
  std::vector<std::string> passes_;
  bool open_ = false;
};

// Writes `time_ns.<pass>` for each pass and `time_ns.total` into an image's metadata, so a
// result file carries what it cost.
void recordPassTimes(const std::vector<PassTime>& times, std::map<std::string, std::string>& metadata);

}  // namespace fxt::vk
