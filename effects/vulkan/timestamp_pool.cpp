#include "effects/vulkan/timestamp_pool.h"

#include "core/error.h"
#include "effects/vulkan/vk_result.h"
#include "effects/vulkan/vk_struct.h"
#include "effects/vulkan/vulkan_context.h"

namespace fxt::vk {

TimestampPool::TimestampPool(const VulkanContext& context, std::uint32_t maxPasses)
    : device_(context.device()),
      maxPasses_(maxPasses),
      validBits_(context.info().timestampValidBits),
      periodNs_(context.info().timestampPeriodNs) {
  FXT_CHECK(maxPasses > 0);
  auto eventInfo = vkStruct<VkEventCreateInfo>(VK_STRUCTURE_TYPE_EVENT_CREATE_INFO);
  for (std::uint32_t i = 0; i < maxPasses; ++i) {
    VkEvent event = VK_NULL_HANDLE;
    FXT_VK_CHECK(vkCreateEvent(device_, &eventInfo, nullptr, &event));
    passEnds_.emplace_back(device_, event);
  }
  if (!supported()) return;
  auto info = vkStruct<VkQueryPoolCreateInfo>(VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO);
  info.queryType = VK_QUERY_TYPE_TIMESTAMP;
  info.queryCount = 2 * maxPasses;
  VkQueryPool pool = VK_NULL_HANDLE;
  FXT_VK_CHECK(vkCreateQueryPool(device_, &info, nullptr, &pool));
  pool_ = UniqueQueryPool(device_, pool);
}

void TimestampPool::reset(VkCommandBuffer commands) {
  passes_.clear();
  open_ = false;
  if (supported()) vkCmdResetQueryPool(commands, pool_.get(), 0, 2 * maxPasses_);
  for (const auto& event : passEnds_) {
    vkCmdResetEvent2(commands, event.get(), VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT);
  }
}

void TimestampPool::begin(VkCommandBuffer commands, std::string pass) {
  FXT_CHECK_MSG(!open_, "TimestampPool::begin({}) inside another pass", pass);
  FXT_CHECK_MSG(passes_.size() < maxPasses_, "TimestampPool: more than {} passes", maxPasses_);
  open_ = true;
  const auto query = static_cast<std::uint32_t>(2 * passes_.size());
  passes_.push_back(std::move(pass));
  // Written once all earlier commands have finished their compute work: the pass starts here.
  if (supported()) {
    vkCmdWriteTimestamp2(commands, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, pool_.get(), query);
  }
}

void TimestampPool::end(VkCommandBuffer commands) {
  FXT_CHECK_MSG(open_, "TimestampPool::end() without begin()");
  open_ = false;
  const auto query = static_cast<std::uint32_t>(2 * passes_.size() - 1);
  // Written once the pass's dispatches have finished their compute work.
  if (supported()) {
    vkCmdWriteTimestamp2(commands, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, pool_.get(), query);
  }
  // Set, for the host to see, once the same work has finished.
  auto barrier = vkStruct<VkMemoryBarrier2>(VK_STRUCTURE_TYPE_MEMORY_BARRIER_2);
  barrier.srcStageMask = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
  barrier.dstStageMask = VK_PIPELINE_STAGE_2_HOST_BIT;
  auto dependency = vkStruct<VkDependencyInfo>(VK_STRUCTURE_TYPE_DEPENDENCY_INFO);
  dependency.memoryBarrierCount = 1;
  dependency.pMemoryBarriers = &barrier;
  vkCmdSetEvent2(commands, passEnds_[passes_.size() - 1].get(), &dependency);
}

std::vector<PassTime> TimestampPool::results() const {
  FXT_CHECK_MSG(!open_, "TimestampPool::results() with a pass still open");
  std::vector<PassTime> out;
  if (!supported() || passes_.empty()) return out;
  std::vector<std::uint64_t> ticks(2 * passes_.size());
  FXT_VK_CHECK(vkGetQueryPoolResults(
      device_, pool_.get(), 0, static_cast<std::uint32_t>(ticks.size()),
      ticks.size() * sizeof(std::uint64_t), ticks.data(), sizeof(std::uint64_t),
      VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
  // Only the low validBits count; unsigned subtraction under the mask survives one wraparound.
  const std::uint64_t mask = validBits_ >= 64 ? ~0ull : (1ull << validBits_) - 1;
  for (std::size_t i = 0; i < passes_.size(); ++i) {
    const std::uint64_t elapsed = (ticks[2 * i + 1] - ticks[2 * i]) & mask;
    out.push_back({passes_[i], static_cast<double>(elapsed) * periodNs_});
  }
  return out;
}

std::optional<std::string> TimestampPool::unfinishedPass() const {
  for (std::size_t i = 0; i < passes_.size(); ++i) {
    if (vkGetEventStatus(device_, passEnds_[i].get()) != VK_EVENT_SET) return passes_[i];
  }
  return std::nullopt;
}

void recordPassTimes(const std::vector<PassTime>& times, std::map<std::string, std::string>& metadata) {
  double total = 0.0;
  for (const auto& t : times) {
    metadata["time_ns." + t.pass] = fmt::format("{:.0f}", t.nanoseconds);
    total += t.nanoseconds;
  }
  if (!times.empty()) metadata["time_ns.total"] = fmt::format("{:.0f}", total);
}

}  // namespace fxt::vk
