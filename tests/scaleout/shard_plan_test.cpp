// The partition of a plan into shards and the cost it balances: known answers for the cost
// model, and properties of the partition (every row once, a truth's rows together, the same
// answer every time, balance within one group of the mean).
#include "pipeline/shard_plan.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <numeric>
#include <set>

#include "core/error.h"
#include "pipeline/cost_model.h"
#include "support/temp_dir.h"
#include "support/test_versions.h"

namespace fxt::shard_plan_test {
namespace {

using ::testing::HasSubstr;

using testing::someVersions;

// 2 scenes x 4 AO budgets, and motion blur (cornell-box only): 9 truth groups of 2 rows each.
SweepPlan nineGroups() {
  return buildPlan(parseSweepSpec(R"({
    "scenes": ["cornell-box", "floor-wall"], "resolution": [32, 18],
    "truth": {"ao": {"max_samples": [64, 128], "target_stderr": [0.05, 0.0], "heightfield": false},
              "motion_blur": {"max_samples": 64, "target_stderr": 0.05}},
    "ao": [{"tier": ["current-gen", "dx11"], "radius": 0.5}],
    "motion_blur": [{"tier": ["current-gen", "dx11"]}]})", "t.sweep.json"), someVersions());
}

std::string errorOf(const std::string& text) {
  try {
    (void)parseShardSelection(text);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(ShardSelection, ParsesIOfNAndRefusesTheRest) {
  const ShardSelection s = parseShardSelection("3/4");
  EXPECT_EQ(s.index, 3);
  EXPECT_EQ(s.count, 4);
  EXPECT_THAT(errorOf("4/4"), HasSubstr("I must be in [0, 3]"));
  EXPECT_THAT(errorOf("0/0"), HasSubstr("N must be in"));
  EXPECT_THAT(errorOf("1"), HasSubstr("expected I/N"));
  EXPECT_THAT(errorOf("-1/4"), HasSubstr("I must be in"));
  EXPECT_THAT(errorOf("1/4x"), HasSubstr("expected I/N"));
}

TEST(CostModel, SamplesFollowTheBudgetAndTheTarget) {
  EXPECT_EQ(estimatedSamplesPerPixel(64, 4096, 0.0), 4096);    // no target: the whole budget
  EXPECT_EQ(estimatedSamplesPerPixel(64, 4096, 0.05), 100);    // 0.25 / 0.05^2
  EXPECT_EQ(estimatedSamplesPerPixel(64, 4096, 0.1), 64);      // 25, below the first round
  EXPECT_EQ(estimatedSamplesPerPixel(64, 4096, 0.005), 4096);  // 10000, capped
  EXPECT_EQ(estimatedSamplesPerPixel(64, 32, 0.5), 32);        // a first round above the cap
}

TEST(CostModel, RaysAndTapPixelsOfAPlan) {
  const SweepPlan plan = nineGroups();
  ASSERT_EQ(plan.aoTruths.size(), 8u);
  for (const AoTruthJob& t : plan.aoTruths) {
    const std::int64_t spp = t.settings.targetStderr == 0.0 ? t.settings.maxSamples
                                                             : std::min<std::int64_t>(100, t.settings.maxSamples);
    EXPECT_EQ(aoTruthRays(plan, t), 32 * 18 * (1 + spp));
  }
  for (const RowJob& r : plan.rows) {
    const int taps = r.ao ? r.ao->taps : r.motionBlur->taps;
    EXPECT_EQ(rowTapPixels(plan, r), 32 * 18 * taps * (plan.timingRepeats + 1));
  }
  CostRates rates;
  rates.aoRaysPerSecond = 1e6;
  rates.mbRaysPerSecond = 5e5;
  rates.mbShareOfBound = 0.5;
  EXPECT_DOUBLE_EQ(truthSeconds(EffectKind::Ao, 2'000'000, rates), 2.0);
  EXPECT_DOUBLE_EQ(truthSeconds(EffectKind::MotionBlur, 2'000'000, rates), 2.0);  // half the bound
  EXPECT_DOUBLE_EQ(rowSeconds(100'000, static_cast<std::int64_t>(kReferenceTapPixelsPerSecond)),
                   kReferenceRowSeconds + 100'000 * kReferenceMetricSecondsPerPixel + 1.0);
  // The partition's units: microseconds at the reference rates.
  EXPECT_EQ(truthCostMicros(EffectKind::Ao, static_cast<std::int64_t>(kReferenceAoRaysPerSecond)), 1'000'000);
  EXPECT_EQ(truthCostMicros(EffectKind::MotionBlur, static_cast<std::int64_t>(kReferenceMbRaysPerSecond) / 2), 500'000);
  EXPECT_EQ(rowCostMicros(0, 0), static_cast<std::int64_t>(kReferenceRowSeconds * 1e6));
}

TEST(ShardPlan, ATruthAndItsRowsStayTogetherAndEveryRowRunsOnce) {
  const SweepPlan plan = nineGroups();
  for (const int n : {1, 2, 3, 4, 7, 9}) {
    const ShardPartition p = partitionPlan(plan, n);
    ASSERT_EQ(p.groups.size(), 9u);
    std::multiset<std::string> keys;
    std::map<std::pair<EffectKind, std::size_t>, std::set<int>> shardsOfTruth;
    for (int i = 0; i < n; ++i) {
      SweepPlan part = plan;
      keepShard(part, p, i);
      for (const RowJob& r : part.rows) {
        keys.insert(r.key);
        shardsOfTruth[{r.effect, r.truth}].insert(i);
      }
    }
    std::multiset<std::string> all;
    for (const RowJob& r : plan.rows) all.insert(r.key);
    EXPECT_EQ(keys, all) << n << " shards";
    for (const auto& [truth, shards] : shardsOfTruth) EXPECT_EQ(shards.size(), 1u) << n << " shards";
    // Greedy largest-first: no shard exceeds the mean by more than the largest group.
    const std::int64_t total = std::accumulate(p.load.begin(), p.load.end(), std::int64_t{0});
    std::int64_t largest = 0;
    for (const auto& g : p.groups) largest = std::max(largest, g.cost());
    for (const std::int64_t load : p.load) EXPECT_LE(load, total / n + largest) << n << " shards";
  }
}

TEST(ShardPlan, IsTheSameEveryTimeAndBalancesEqualGroups) {
  const SweepPlan plan = nineGroups();
  const ShardPartition a = partitionPlan(plan, 4);
  const ShardPartition b = partitionPlan(nineGroups(), 4);
  EXPECT_EQ(a.shardOf, b.shardOf);
  EXPECT_EQ(a.load, b.load);
  // The spec order of truths does not change what a group costs, nor where the largest goes.
  std::int64_t largest = 0;
  std::size_t at = 0;
  for (std::size_t g = 0; g < a.groups.size(); ++g) {
    if (a.groups[g].cost() > largest) largest = a.groups[g].cost(), at = g;
  }
  EXPECT_EQ(a.shardOf[at], 0);  // the largest goes first, to the first of four empty shards
}

TEST(ShardPlan, SaysWhenGroupsAreTooCoarse) {
  const SweepPlan plan = nineGroups();
  const ShardPartition p = partitionPlan(plan, 12);
  EXPECT_THAT(p.coarseness(), HasSubstr("only 9 truth groups for 12 shards: 3 shards get nothing"));
  SweepPlan empty = plan;
  keepShard(empty, p, 11);
  EXPECT_TRUE(empty.rows.empty());
  for (const PlannedScene& s : empty.scenes) EXPECT_THAT(s.skipped, HasSubstr("other shards than 11/12"));
  // One max-budget group dwarfs the rest: the largest shard is that group.
  const SweepPlan lopsided = buildPlan(parseSweepSpec(R"({
    "scenes": ["floor-wall"], "resolution": [320, 180],
    "truth": {"ao": {"max_samples": [64, 8192], "target_stderr": 0.0, "heightfield": false}},
    "ao": [{"tier": "dx11", "radius": 0.5}]})", "t.sweep.json"), someVersions());
  const ShardPartition q = partitionPlan(lopsided, 2);
  EXPECT_THAT(q.coarseness(), HasSubstr("the largest truth group (floor-wall truth ao r=0.5 (max 8192, stderr 0)) is 9"));
  EXPECT_GT(q.imbalance(), 1.8);
  EXPECT_EQ(partitionPlan(plan, 2).coarseness(), "");
}

TEST(ShardPlan, IdenticalTruthsOfTwoScenesAreOneGroup) {
  // The library's floor-wall and a copy of its manifest elsewhere: two scene ids, one content,
  // one truth key: one group, so the truth is computed once, in one shard.
  testing::TempDir dir;
  const std::filesystem::path copy = dir / "fw.scene.json";
  std::filesystem::copy_file(std::filesystem::path(FXTRUTH_SOURCE_DIR) / "scenes/library/floor-wall.scene.json", copy);
  const SweepPlan plan = buildPlan(parseSweepSpec(R"({
    "scenes": ["floor-wall", ")" + copy.string() + R"("], "resolution": [32, 18],
    "truth": {"ao": {"max_samples": 64, "target_stderr": 0.05, "heightfield": false}},
    "ao": [{"tier": "dx11", "radius": 0.5}]})", "t.sweep.json"), someVersions());
  ASSERT_EQ(plan.aoTruths.size(), 2u);
  ASSERT_EQ(plan.aoTruths[0].keys, plan.aoTruths[1].keys);
  const std::vector<TruthGroup> groups = truthGroups(plan);
  ASSERT_EQ(groups.size(), 1u);
  EXPECT_EQ(groups[0].truths.size(), 2u);
  EXPECT_EQ(groups[0].rows.size(), 2u);
  EXPECT_EQ(groups[0].rays, 32 * 18 * 65);  // counted once: 64 samples (the cap) + the primary ray
}

}  // namespace
}  // namespace fxt::shard_plan_test
