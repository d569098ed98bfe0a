// Device times over repeated runs of one effect: the median per pass and of the total, with the
// spread of the total, after a warm-up run (drivers may compile a pipeline on its first
// dispatch). One timing is noise (the same shader measured 1.52, 2.58 and 6.32 ms across runs
// on a shared machine); a median of N with its range is a number one can compare.
#pragma once

#include <algorithm>
#include <span>
#include <utility>
#include <vector>

#include "core/error.h"
#include "effects/vulkan/timestamp_pool.h"

namespace fxt {

inline double medianOf(std::vector<double> v) {
  FXT_CHECK(!v.empty());
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// `Run` is any effect's run result with a `passTimes` vector (the same passes in every run).
template <typename Run>
std::vector<vk::PassTime> medianPassTimes(std::span<const Run> runs) {
  FXT_CHECK(!runs.empty());
  std::vector<vk::PassTime> out = runs.front().passTimes;
  for (std::size_t p = 0; p < out.size(); ++p) {
    std::vector<double> ns;
    for (const auto& r : runs) ns.push_back(r.passTimes[p].nanoseconds);
    out[p].nanoseconds = medianOf(std::move(ns));
  }
  return out;
}

struct TotalTime {
  double medianMs = 0.0;
  double minMs = 0.0;
  double maxMs = 0.0;
};

template <typename Run>
TotalTime totalTime(std::span<const Run> runs) {
  std::vector<double> ms;
  for (const auto& r : runs) {
    double ns = 0.0;
    for (const auto& t : r.passTimes) ns += t.nanoseconds;
    ms.push_back(ns * 1e-6);
  }
  const auto [lo, hi] = std::minmax_element(ms.begin(), ms.end());
  return {medianOf(ms), *lo, *hi};
}

template <typename Run>
struct TimedRun {
  Run run;  // the warm-up run's output, its passTimes replaced by the timed runs' per-pass medians
  TotalTime total;
  int repeats = 0;
};

// One warm-up run, `runOnce(false)`: the output, read back and checked. Then `repeats` timed
// ones, `runOnce(true)`: the same passes on the same inputs (every run gives the same bits), of
// which only the device times are read, so a row does not pay four read-backs and checks.
// `beforeTiming()` runs between the two: whatever it waits for must not overlap the timing.
template <typename RunOnce, typename BeforeTiming>
auto timedRuns(int repeats, RunOnce&& runOnce, BeforeTiming&& beforeTiming) {
  using Run = decltype(runOnce(false));
  FXT_CHECK(repeats >= 1);
  Run output = runOnce(false);
  beforeTiming();
  std::vector<Run> runs;
  for (int i = 0; i < repeats; ++i) runs.push_back(runOnce(true));
  TimedRun<Run> out;
  out.total = totalTime<Run>(runs);
  const auto medians = medianPassTimes<Run>(runs);
  out.run = std::move(output);
  out.run.passTimes = medians;
  out.repeats = repeats;
  return out;
}

template <typename RunOnce>
auto timedRuns(int repeats, RunOnce&& runOnce) {
  return timedRuns(repeats, std::forward<RunOnce>(runOnce), [] {});
}

}  // namespace fxt
