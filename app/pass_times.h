// The printout of per-pass device times (medians over repeated runs: pipeline/pass_timing.h).
#pragma once

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <span>
#include <vector>

#include "effects/vulkan/timestamp_pool.h"
#include "pipeline/pass_timing.h"

namespace fxt::app {

using fxt::medianPassTimes;  // pipeline/pass_timing.h

// Prints each pass's time, their total, and where the result went.
inline void printPassTimes(const std::vector<vk::PassTime>& times, const std::filesystem::path& result) {
  double total = 0.0;
  for (const auto& t : times) {
    fmt::print("  {:<16} {:9.3f} ms\n", t.pass, t.nanoseconds * 1e-6);
    total += t.nanoseconds;
  }
  if (times.empty()) fmt::print("  (the device's queue has no timestamps)\n");
  fmt::print("  {:<16} {:9.3f} ms\n-> {}\n", "total", total * 1e-6, result.string());
}

}  // namespace fxt::app
