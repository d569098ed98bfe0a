// The plan as data, without running it: truth budgets as an axis, exact keys, unique scene ids.
#include "pipeline/sweep_plan.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "core/error.h"
#include "support/temp_dir.h"
#include "support/test_versions.h"

namespace fxt::sweep_plan_test {
namespace {

using ::testing::HasSubstr;

using testing::someVersions;

std::string errorOf(const std::string& spec) {
  try {
    (void)buildPlan(parseSweepSpec(spec, "t.sweep.json"), someVersions());
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(SweepPlan, TruthBudgetIsAnAxis) {
  const SweepPlan plan = buildPlan(parseSweepSpec(R"({
    "scenes": ["floor-wall"], "resolution": [32, 18],
    "truth": {"ao": {"max_samples": [128, 256], "target_stderr": [0.02, 0.01]}},
    "ao": [{"tier": ["current-gen", "dx11"], "radius": 0.5}]})", "t.sweep.json"), someVersions());
  ASSERT_EQ(plan.aoTruths.size(), 4u);
  EXPECT_EQ(plan.rows.size(), 8u);
  std::set<std::pair<int, double>> budgets;
  std::set<std::string> truthKeys, rowKeys;
  for (const auto& t : plan.aoTruths) {
    budgets.insert({t.settings.maxSamples, t.settings.targetStderr});
    truthKeys.insert(t.keys.at(0));
  }
  for (const auto& r : plan.rows) rowKeys.insert(r.key);
  EXPECT_EQ(budgets.size(), 4u);
  EXPECT_EQ(truthKeys.size(), 4u);
  EXPECT_EQ(rowKeys.size(), 8u);
  // Budgets that are not axes say so.
  EXPECT_THAT(errorOf(R"({"scenes": ["cornell-box"], "truth": {"motion_blur": {"exposure": [0.25, 0.5]}},
                          "motion_blur": [{}]})"),
              HasSubstr("exposure: a single value"));
  EXPECT_THAT(errorOf(R"({"scenes": ["floor-wall"], "truth": {"ao": {"max_samples": [1, 256]}}, "ao": [{}]})"),
              HasSubstr("truth.ao"));
}

TEST(SweepPlan, SettingsDifferingInTheSeventhDigitAreTwoRows) {
  const SweepPlan plan = buildPlan(parseSweepSpec(R"({
    "scenes": ["floor-wall"], "resolution": [32, 18],
    "ao": [{"tier": "dx11", "radius": [0.25, 0.2500001]},
           {"tier": "dx11", "radius": 0.25, "blur_depth_sensitivity": [26, 26.000001]}]})", "t.sweep.json"),
                                  someVersions());
  ASSERT_EQ(plan.rows.size(), 4u);
  std::set<std::string> keys;
  for (const auto& r : plan.rows) keys.insert(r.key);
  EXPECT_EQ(keys.size(), 4u);
  // Two radii, two truth images: one trace to both.
  ASSERT_EQ(plan.aoTruths.size(), 1u);
  EXPECT_EQ(plan.aoTruths[0].settings.radii.size(), 2u);
}

TEST(SweepPlan, KeysFollowTheVersionsAndTheTimingRepeats) {
  const SweepSpec spec = parseSweepSpec(R"({"scenes": ["cornell-box"], "resolution": [32, 18],
      "ao": [{"tier": "dx11"}], "motion_blur": [{"tier": "dx11"}]})", "t.sweep.json");
  const SweepPlan a = buildPlan(spec, someVersions());
  Versions other = someVersions();
  other.shadersHash = "0124";  // one edited shader file
  const SweepPlan b = buildPlan(spec, other);
  other = someVersions();
  other.device = "another device";
  const SweepPlan c = buildPlan(spec, other);
  SweepSpec repeats = spec;
  repeats.timingRepeats = 5;
  const SweepPlan d = buildPlan(repeats, someVersions());
  ASSERT_GE(a.rows.size(), 2u);
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    EXPECT_NE(a.rows[i].key, b.rows[i].key);
    EXPECT_NE(a.rows[i].key, c.rows[i].key);
    EXPECT_NE(a.rows[i].key, d.rows[i].key);
    EXPECT_EQ(a.rows[i].key, buildPlan(spec, someVersions()).rows[i].key);  // and nothing else
  }
}

TEST(SweepPlan, ScenesOfOneNameFromTwoFoldersGetTwoIds) {
  testing::TempDir dir;
  const std::string manifest = R"({"name": "room", "effects": {"ao": {"radii": [0.5]}}, "resolution": [32, 18],
    "camera": {"position": [0, 1.6, 4], "look_at": [0, 0.4, 0]},
    "objects": [{"name": "floor", "shape": "plane", "size": [40, 40]}]})";
  for (const char* sub : {"a", "b"}) {
    std::filesystem::create_directories(dir / sub);
    std::ofstream(dir / sub / "room.scene.json") << manifest;
  }
  const std::string spec = fmt::format(R"({{"scenes": ["{}", "{}"], "ao": [{{"tier": "dx11"}}]}})",
                                       (dir / "a" / "room.scene.json").string(),
                                       (dir / "b" / "room.scene.json").string());
  SweepPlan plan;
  try {
    plan = buildPlan(parseSweepSpec(spec, "t.sweep.json"), someVersions());
  } catch (const Error& e) {
    FAIL() << e.what();
  }
  ASSERT_EQ(plan.scenes.size(), 2u);
  EXPECT_NE(plan.scenes[0].id, plan.scenes[1].id);
  EXPECT_THAT(plan.scenes[0].id, HasSubstr("room-"));
  EXPECT_NE(rowImageStem(plan, plan.rows[0]), rowImageStem(plan, plan.rows[1]));
  // The same file twice is a mistake.
  const std::string twice = fmt::format(R"({{"scenes": ["{0}", "{0}"], "ao": [{{"tier": "dx11"}}]}})",
                                        (dir / "a" / "room.scene.json").string());
  EXPECT_THAT(errorOf(twice), HasSubstr("listed twice"));
}

TEST(SweepPlan, ScenesGetOnlyTheEffectsTheyAskFor) {
  const SweepPlan plan = buildPlan(parseSweepSpec(R"({"scenes": ["floor-wall", "cornell-box"],
      "resolution": [32, 18], "ao": [{"tier": "dx11", "radius": 0.5}], "motion_blur": [{"tier": "dx11"}]})",
                                                  "t.sweep.json"),
                                   someVersions());
  ASSERT_EQ(plan.scenes.size(), 2u);
  EXPECT_TRUE(plan.scenes[0].ao);
  EXPECT_FALSE(plan.scenes[0].motionBlur);
  for (const auto& t : plan.mbTruths) EXPECT_EQ(t.scene, 1u);
  EXPECT_EQ(plan.rows.size(), 3u);
}

}  // namespace
}  // namespace fxt::sweep_plan_test
