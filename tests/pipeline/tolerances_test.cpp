// Tolerances as data: the shipped file is the built-in default, rules override by glob, limits
// judge growth by max(abs, rel * |baseline|), and bad files name the field.
#include "pipeline/tolerances.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "pipeline/plan_filter.h"

namespace fxt::tolerances_test {
namespace {

using ::testing::HasSubstr;

TEST(Tolerances, TheShippedFileIsTheBuiltInDefault) {
  const Tolerances file = loadTolerances(std::string(FXTRUTH_SOURCE_DIR) + "/sweeps/gate.tolerances.json");
  const Tolerances builtIn = defaultTolerances();
  const auto a = file.resolve("cornell-box", "ao", "dx11", "all");
  const auto b = builtIn.resolve("cornell-box", "ao", "dx11", "all");
  ASSERT_EQ(a.truth.size(), b.truth.size());
  for (const auto& [metric, limit] : a.truth) {
    EXPECT_EQ(limit.failLimit(0.1), b.truth.at(metric).failLimit(0.1)) << metric;
    EXPECT_EQ(limit.warnLimit(0.1), b.truth.at(metric).warnLimit(0.1)) << metric;
  }
  EXPECT_EQ(a.output.size(), b.output.size());
  EXPECT_EQ(a.changedThreshold, b.changedThreshold);
  EXPECT_EQ(file.noiseZ, builtIn.noiseZ);
}

TEST(Tolerances, LimitsAreTheLooserOfAbsoluteAndRelative) {
  Limit l;
  l.failAbs = 0.001;
  l.failRel = 0.05;
  l.warnAbs = 0.0005;
  EXPECT_EQ(l.judge(0.0009, 0.01), Limit::Level::Warn);   // limit max(0.001, 0.0005)
  EXPECT_EQ(l.judge(0.0011, 0.01), Limit::Level::Fail);
  EXPECT_EQ(l.judge(0.0011, 0.1), Limit::Level::Warn);    // 5% of 0.1 = 0.005
  EXPECT_EQ(l.judge(0.006, 0.1), Limit::Level::Fail);
  EXPECT_EQ(l.judge(-1.0, 0.1), Limit::Level::Pass);      // shrinking is never a regression
  EXPECT_EQ(l.judge(INFINITY, 0.1), Limit::Level::Fail);
  EXPECT_EQ(Limit{}.judge(1e9, 0.0), Limit::Level::Pass);  // no level set: never triggers
}

TEST(Tolerances, LaterRulesOverrideEarlierOnesByGlob) {
  const Tolerances t = parseTolerances(R"({"rules": [
      {"truth": {"rmse": {"fail_abs": 0.01}}, "output": {"max_diff": {"fail_abs": 0.1}}},
      {"scene": "hard-*", "effect": "motion_blur", "truth": {"rmse": {"fail_abs": 0.05}}},
      {"setting": "dx11*", "mask": "edges", "changed_threshold": 0.5}]})",
                                       "t.json");
  EXPECT_EQ(t.resolve("cornell-box", "motion_blur", "dx11", "all").truth.at("rmse").failLimit(0), 0.01);
  EXPECT_EQ(t.resolve("hard-cases", "motion_blur", "dx11", "all").truth.at("rmse").failLimit(0), 0.05);
  EXPECT_EQ(t.resolve("hard-cases", "ao", "dx11", "all").truth.at("rmse").failLimit(0), 0.01);
  EXPECT_EQ(t.resolve("x", "ao", "dx11 taps=4", "edges").changedThreshold, 0.5);
  EXPECT_NE(t.resolve("x", "ao", "current-gen", "edges").changedThreshold, 0.5);
  EXPECT_EQ(t.resolve("x", "ao", "dx11", "all").output.at("max_diff").failLimit(0), 0.1);
}

TEST(Tolerances, BadFilesNameTheField) {
  const auto errorOf = [](const std::string& text) -> std::string {
    try {
      (void)parseTolerances(text, "t.json");
    } catch (const Error& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_THAT(errorOf(R"({"rules": [{"truth": {"rmsee": {"fail_abs": 1}}}]})"), HasSubstr("rmsee: unknown metric"));
  EXPECT_THAT(errorOf(R"({"rules": [{"truth": {"rmse": {"fail_abs": -1}}}]})"), HasSubstr("fail_abs"));
  EXPECT_THAT(errorOf(R"({"rules": [{"truth": {"rmse": {"fail": 1}}}]})"), HasSubstr("'fail'"));
  EXPECT_THAT(errorOf(R"({"rules": []})"), HasSubstr("t.json: rules"));
  EXPECT_THAT(errorOf(R"({"rules": [{"scene": ""}]})"), HasSubstr("empty pattern"));
  EXPECT_THAT(errorOf(R"({"rules": [{}], "noise_z": 0})"), HasSubstr("noise_z"));
  EXPECT_THAT(errorOf("{"), HasSubstr("malformed JSON"));
}

TEST(PlanFilter, KeysAndGlobs) {
  const PlanFilter f = parsePlanFilter({"scene=cornell*", "effect=ao", "effect=motion_blur", "setting=dx11*"});
  EXPECT_TRUE(f.matches("cornell-box", "cornell-box", "ao", "dx11 taps=4"));
  EXPECT_TRUE(f.matches("cornell-box", "cornell-box", "motion_blur", "dx11"));
  EXPECT_FALSE(f.matches("suzanne", "suzanne", "ao", "dx11"));
  EXPECT_FALSE(f.matches("cornell-box", "cornell-box", "ao", "current-gen"));
  EXPECT_TRUE(parsePlanFilter({}).matches("a", "a", "ao", "x"));
  EXPECT_TRUE(parsePlanFilter({"suz*"}).matches("suzanne", "suzanne", "ao", "x"));  // a bare glob is a scene
  EXPECT_THROW((void)parsePlanFilter({"colour=red"}), Error);
  EXPECT_THROW((void)parsePlanFilter({"scene="}), Error);
}

}  // namespace
}  // namespace fxt::tolerances_test
