// `fxtruth report` as a user runs it: a folder that is not a run's output is bad input (exit 2,
// naming results.json); --help lists the options.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/run_binary.h"

namespace fxt::report_cli_test {
namespace {

using ::testing::HasSubstr;
using testing::runFxtruth;

TEST(ReportCli, AFolderWithoutResultsIsBadInput) {
  testing::TempDir dir;
  const auto r = runFxtruth(dir, "report " + dir.path().string());
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("results.json"));
  EXPECT_FALSE(std::filesystem::exists(dir / "report"));
}

TEST(ReportCli, AMissingFolderIsBadInput) {
  testing::TempDir dir;
  const auto r = runFxtruth(dir, "report " + (dir / "no-such").string());
  EXPECT_EQ(r.exitCode, 2) << r.output;
}

TEST(ReportCli, HelpNamesTheOptions) {
  testing::TempDir dir;
  const auto r = runFxtruth(dir, "report --help");
  EXPECT_EQ(r.exitCode, 0);
  EXPECT_THAT(r.output, HasSubstr("--baseline"));
  EXPECT_THAT(r.output, HasSubstr("file://"));
}

}  // namespace
}  // namespace fxt::report_cli_test
