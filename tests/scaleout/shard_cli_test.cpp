// Shards through the real `fxtruth sweep`: N shards on one store, run one after another or all
// at once (with two copies of one shard racing), then --assemble: nothing computed, and every
// table equal to a single-process run's cell for cell outside the timing columns
// (compare_tables.py). The dry-run prints the cost model and the partition.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <regex>

#include "support/run_binary.h"

namespace fxt::shard_cli_test {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// 2 scenes x 2 AO budgets, and motion blur (cornell-box only), 2 tiers each: 5 truth groups,
// 10 rows.
constexpr const char* kSmallSpec = R"({
  "name": "small",
  "scenes": ["cornell-box", "floor-wall"],
  "resolution": [32, 18],
  "truth": {"ao": {"max_samples": [64, 128], "target_stderr": 0.05, "heightfield": false},
            "motion_blur": {"max_samples": 64, "target_stderr": 0.05}},
  "ao": [{"tier": ["current-gen", "dx11"], "radius": 0.5}],
  "motion_blur": [{"tier": ["current-gen", "dx11"]}]
})";

std::string command(const testing::TempDir& dir, const std::string& args) {
  return "XDG_CACHE_HOME=" + (dir / "xdg-cache").string() + " " + FXTRUTH_BINARY + " " + args + " 2>&1";
}

testing::CommandResult finish(FILE* pipe) {
  testing::CommandResult r;
  std::array<char, 4096> buf;
  while (std::fgets(buf.data(), buf.size(), pipe)) r.output += buf.data();
  const int status = ::pclose(pipe);
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

testing::CommandResult compareTables(const fs::path& a, const fs::path& b) {
  FILE* pipe = ::popen(("python3 " FXTRUTH_COMPARE_TABLES " '" + a.string() + "' '" + b.string() + "' 2>&1").c_str(), "r");
  if (!pipe) return {};
  return finish(pipe);
}

std::vector<std::string> temporaries(const fs::path& dir) {
  std::vector<std::string> found;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.path().filename().string().find(".tmp") != std::string::npos) found.push_back(e.path().string());
  }
  return found;
}

struct Sweep {
  testing::TempDir dir;
  fs::path spec = dir.write("small.sweep.json", kSmallSpec);

  testing::CommandResult run(const std::string& args) {
    return testing::runFxtruth(dir, "sweep " + spec.string() + " --no-images " + args);
  }
  std::string shardArgs(int i, int n, const std::string& out) {
    return "sweep " + spec.string() + " --no-images --shard " + std::to_string(i) + "/" + std::to_string(n) +
           " --cache " + (dir / "store").string() + " -o " + (dir / out).string();
  }
};

TEST(ShardCli, FourShardsThenAssembleEqualOneProcessBitForBit) {
  Sweep s;
  const auto local = s.run("-o " + (s.dir / "local").string());
  ASSERT_EQ(local.exitCode, 0) << local.output;
  ASSERT_THAT(local.output, HasSubstr("10 rows (10 computed, 0 reused)"));
  int rows = 0;
  for (int i = 0; i < 4; ++i) {
    const auto shard = testing::runFxtruth(s.dir, s.shardArgs(i, 4, "shard" + std::to_string(i)));
    ASSERT_EQ(shard.exitCode, 0) << shard.output;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(shard.output, m, std::regex(R"((\d+) rows \((\d+) computed, 0 reused\))")))
        << shard.output;
    EXPECT_EQ(m[1], m[2]);
    rows += std::stoi(m[1]);
  }
  EXPECT_EQ(rows, 10);  // every row once

  const auto assembled = s.run("--assemble --cache " + (s.dir / "store").string() + " -o " + (s.dir / "all").string());
  ASSERT_EQ(assembled.exitCode, 0) << assembled.output;
  EXPECT_THAT(assembled.output, HasSubstr("10 rows (0 computed, 10 reused); ground truth 0 computed"));
  const auto same = compareTables(s.dir / "local", s.dir / "all");
  EXPECT_EQ(same.exitCode, 0) << same.output;
  EXPECT_THAT(same.output, HasSubstr("equal: "));

  // A row missing from the store: --assemble says so and computes nothing.
  const fs::path rowsDir = s.dir / "store/rows";
  ASSERT_TRUE(fs::exists(rowsDir));
  fs::remove(fs::directory_iterator(rowsDir)->path());
  const auto missing = s.run("--assemble --cache " + (s.dir / "store").string() + " -o " + (s.dir / "again").string());
  EXPECT_EQ(missing.exitCode, 2) << missing.output;
  EXPECT_THAT(missing.output, HasSubstr("--assemble: 1 of 10 rows are not in the store"));
  EXPECT_THAT(missing.output, HasSubstr("--shard I/N"));
  EXPECT_FALSE(fs::exists(s.dir / "again/results.csv"));
}

TEST(ShardCli, ShardsRacingOnOneStoreAllSucceedAndAssembleToOneProcess) {
  Sweep s;
  const auto local = s.run("-o " + (s.dir / "local").string());
  ASSERT_EQ(local.exitCode, 0) << local.output;
  // Three shards at once, and shard 1 twice more: the copies race for the same truth entries
  // and rows (identical truths, rows differing only in timing; the last rename wins).
  std::vector<FILE*> running;
  for (const auto& [shard, out] : std::vector<std::pair<int, std::string>>{{0, "a0"}, {1, "a1"}, {2, "a2"}, {1, "b1"}, {1, "c1"}}) {
    running.push_back(::popen(command(s.dir, s.shardArgs(shard, 3, out)).c_str(), "r"));
    ASSERT_NE(running.back(), nullptr);
  }
  for (FILE* p : running) {
    const auto r = finish(p);
    EXPECT_EQ(r.exitCode, 0) << r.output;
    EXPECT_THAT(r.output, ::testing::Not(HasSubstr("damaged")));
  }
  EXPECT_THAT(temporaries(s.dir / "store"), ::testing::IsEmpty());
  const auto assembled = s.run("--assemble --cache " + (s.dir / "store").string() + " -o " + (s.dir / "all").string());
  ASSERT_EQ(assembled.exitCode, 0) << assembled.output;
  EXPECT_THAT(assembled.output, HasSubstr("(0 computed, 10 reused); ground truth 0 computed"));
  const auto same = compareTables(s.dir / "local", s.dir / "all");
  EXPECT_EQ(same.exitCode, 0) << same.output;
}

TEST(ShardCli, DryRunPrintsTheCostAndThePartition) {
  Sweep s;
  const auto plan = s.run("--dry-run --shard 1/4 -o " + (s.dir / "out").string());
  ASSERT_EQ(plan.exitCode, 0) << plan.output;
  EXPECT_THAT(plan.output, HasSubstr("shard 1/4):"));
  EXPECT_THAT(plan.output, HasSubstr("Mrays/s"));
  EXPECT_THAT(plan.output, HasSubstr("measured now on this host"));
  EXPECT_THAT(plan.output, ::testing::ContainsRegex("cornell-box truth ao r=0.5 \\(max 128, stderr 0.05\\) +2 rows +rays 5.82e\\+04"));
  EXPECT_THAT(plan.output, HasSubstr("total: 5 truth groups, 10 rows"));
  EXPECT_THAT(plan.output, HasSubstr("<- this shard"));
  EXPECT_THAT(plan.output, HasSubstr("imbalance"));
  // The listing is the shard's: its rows to run, the rest skipped or absent.
  EXPECT_THAT(plan.output, HasSubstr("shade+compare"));
  const auto coarse = s.run("--dry-run --shard 0/8 -o " + (s.dir / "out").string());
  ASSERT_EQ(coarse.exitCode, 0) << coarse.output;
  EXPECT_THAT(coarse.output, HasSubstr("too coarse to balance: only 5 truth groups for 8 shards"));
  // A shard with nothing to do succeeds quietly (an array task of a coarse plan).
  const auto idle = s.run("--shard 7/8 --cache " + (s.dir / "store").string() + " -o " + (s.dir / "idle").string());
  EXPECT_EQ(idle.exitCode, 0) << idle.output;
  EXPECT_THAT(idle.output, HasSubstr("shard 7/8 of 'small': no rows"));
}

TEST(ShardCli, BadShardOptionsExitTwo) {
  Sweep s;
  for (const std::string& args : {std::string("--shard 4/4"), std::string("--shard 1"),
                                  std::string("--shard 0/2 --assemble")}) {
    const auto r = s.run(args + " -o " + (s.dir / "out").string());
    EXPECT_EQ(r.exitCode, 2) << args << "\n" << r.output;
    EXPECT_THAT(r.output, HasSubstr("--shard")) << args;
  }
}

}  // namespace
}  // namespace fxt::shard_cli_test
