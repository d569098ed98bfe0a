// The timing repeats of a row: one full run gives the output, the timed runs only their device
// times, and the per-pass medians and the total's range come from the timed runs alone.
#include "pipeline/pass_timing.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace fxt::pass_timing_test {
namespace {

struct FakeRun {
  std::vector<vk::PassTime> passTimes;
  std::vector<float> output;  // empty for a times-only run, as the effects leave it
};

TEST(PassTiming, TheWarmUpGivesTheOutputAndTheTimedRunsTheTimes) {
  std::vector<bool> calls;
  const double gatherNs[] = {100.0, 7.0, 3.0, 5.0};  // the warm-up's (first) time is an outlier
  const auto timed = timedRuns(3, [&](bool timesOnly) {
    const std::size_t i = calls.size();
    calls.push_back(timesOnly);
    FakeRun run;
    run.passTimes = {{"gather", gatherNs[i]}, {"blur", 2.0 * static_cast<double>(i)}};
    if (!timesOnly) run.output = {0.25f, 0.5f};
    return run;
  });
  EXPECT_EQ(calls, (std::vector<bool>{false, true, true, true}));
  EXPECT_EQ(timed.run.output, (std::vector<float>{0.25f, 0.5f})) << "the output of the full run";
  ASSERT_EQ(timed.run.passTimes.size(), 2u);
  EXPECT_EQ(timed.run.passTimes[0].pass, "gather");
  EXPECT_DOUBLE_EQ(timed.run.passTimes[0].nanoseconds, 5.0) << "median of 7, 3, 5: the warm-up is not timed";
  EXPECT_DOUBLE_EQ(timed.run.passTimes[1].nanoseconds, 4.0) << "median of 2, 4, 6";
  EXPECT_EQ(timed.repeats, 3);
  // The timed runs' totals: 7 + 2, 3 + 4 and 5 + 6 ns.
  EXPECT_DOUBLE_EQ(timed.total.minMs, 7.0 * 1e-6);
  EXPECT_DOUBLE_EQ(timed.total.medianMs, 9.0 * 1e-6);
  EXPECT_DOUBLE_EQ(timed.total.maxMs, 11.0 * 1e-6);
}

}  // namespace
}  // namespace fxt::pass_timing_test
