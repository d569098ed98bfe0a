// Per-pass device times over repeated runs of one effect: the median per pass, after the
// warm-up run (drivers may compile a pipeline on its first dispatch).
#pragma once

#include <algorithm>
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

}  // namespace fxt::app
