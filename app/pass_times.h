// Per-pass device times over repeated runs of one effect: the median per pass, after the
// warm-up run (drivers may compile a pipeline on its first dispatch), and their printout.
#pragma once

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <span>
#include <vector>

#include "effects/vulkan/timestamp_pool.h"

namespace fxt::app {

// `Run` is any effect's run result with a `passTimes` vector (the same passes in every run).
template <typename Run>
std::vector<vk::PassTime> medianPassTimes(std::span<const Run> runs) {
  std::vector<vk::PassTime> out = runs.front().passTimes;
  for (std::size_t p = 0; p < out.size(); ++p) {
    std::vector<double> ns;
    for (const auto& r : runs) ns.push_back(r.passTimes[p].nanoseconds);
    std::sort(ns.begin(), ns.end());
    out[p].nanoseconds =
        ns.size() % 2 ? ns[ns.size() / 2] : 0.5 * (ns[ns.size() / 2 - 1] + ns[ns.size() / 2]);
  }
  return out;
}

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
