#include "core/progress.h"

#include <gtest/gtest.h>

#include <thread>
#include <vector>

namespace fxt::progress_test {
namespace {

TEST(Progress, LinesStylePrintsDecilesAndDone) {
  ::testing::internal::CaptureStderr();
  {
    Progress progress("gbuffer", 100, Progress::Style::Lines, /*lineInterval=*/0.0);
    for (int i = 0; i < 100; ++i) progress.advance();
  }
  const std::string out = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(out.find("gbuffer: 50%"), std::string::npos) << out;
  EXPECT_NE(out.find("gbuffer: done in"), std::string::npos) << out;
  EXPECT_EQ(out.find('\r'), std::string::npos) << "no carriage returns in CI logs";
}

TEST(Progress, LinesStyleStaysQuietForShortWork) {
  ::testing::internal::CaptureStderr();
  {
    Progress progress("quick", 100, Progress::Style::Lines);  // default 5 s between lines
    for (int i = 0; i < 100; ++i) progress.advance();
  }
  const std::string out = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(out.find("quick: 50%"), std::string::npos) << out;
  EXPECT_NE(out.find("quick: done in"), std::string::npos) << out;
}

TEST(Progress, ConcurrentAdvanceCountsEveryUnit) {
  ::testing::internal::CaptureStderr();
  {
    Progress progress("work", 4000, Progress::Style::Lines);
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t) {
      threads.emplace_back([&] {
        for (int i = 0; i < 1000; ++i) progress.advance();
      });
    }
    for (auto& th : threads) th.join();
    EXPECT_EQ(progress.done(), 4000u);
  }
  const std::string out = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(out.find("work: done in"), std::string::npos) << out;
}

TEST(FormatDuration, ShortForms) {
  EXPECT_EQ(formatDuration(12.34), "12.3s");
  EXPECT_EQ(formatDuration(185), "3m05s");
  EXPECT_EQ(formatDuration(3720), "1h02m");
  EXPECT_EQ(formatDuration(-1), "?");
}

}  // namespace
}  // namespace fxt::progress_test
