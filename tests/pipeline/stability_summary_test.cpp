// The breaking-point summary on rows made by hand: curves walk from easy to hard in each
// parameter's own direction, other parameters split curves, the first point past a limit is
// the breaking point (error growth, float-vs-double deviation, out-of-range output, a
// non-finite truth), and the files appear only for sweeps with stress scenes.
#include "pipeline/stability_summary.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "pipeline/stability_columns.h"
#include "support/temp_dir.h"

namespace fxt::stability_summary_test {
namespace {

using ::testing::HasSubstr;

ResultRow row(const std::string& scene, double rmse, double fp, const std::string& depthFormat = "d24",
              double outOfRange = 0.0) {
  ResultRow r;
  r.set("scene", scene).set("effect", std::string("ao")).set("tier", std::string("dx11"));
  r.set("setting", "dx11 depth_format=" + depthFormat).set("depth_format", depthFormat).set("reversed_z", false);
  r.set("normal_encoding", std::string("float")).set("radius", 0.25).set("gt.budget", std::int64_t{0});
  r.set("all.rmse", rmse).set("fp.max", fp).set("fp.rms", fp / 2);
  r.set("output.out_of_range", static_cast<std::int64_t>(outOfRange)).set("gt.nonfinite", std::int64_t{0});
  return r;
}

TEST(StabilitySummary, TheFirstPointPastALimitIsTheBreakingPoint) {
  ResultTable t;
  // distance_m: larger is harder. Error grows by 0.06 at 1e4 (past 0.05), fp passes at 1e5.
  t.add(row("stress-slab.distance_m=100000", 0.20, 5e-3));
  t.add(row("stress-slab.distance_m=1", 0.10, 1e-6));
  t.add(row("stress-slab.distance_m=10000", 0.16, 1e-5));
  t.add(row("stress-slab.distance_m=1000", 0.12, 1e-6));
  t.add(row("cornell-box", 0.9, 1.0));  // not a stress scene: left out
  const auto curves = stabilityCurves(t, StabilityLimits{});
  ASSERT_EQ(curves.size(), 1u);
  const auto& c = curves.front();
  EXPECT_EQ(c.family, "slab");
  EXPECT_EQ(c.axis, "distance_m");
  EXPECT_EQ(c.format, "d24");
  ASSERT_EQ(c.points.size(), 4u);
  EXPECT_EQ(c.points[0].value, 1.0);
  EXPECT_EQ(c.points[3].value, 1e5);
  EXPECT_EQ(c.breaksAt, 2);
  EXPECT_THAT(c.points[2].reason, HasSubstr("all.rmse +0.06 > 0.05"));
  EXPECT_THAT(c.points[3].reason, HasSubstr("fp.max 0.005 > 0.001"));
  // A looser error limit moves it to the float-vs-double one.
  StabilityLimits loose;
  loose.errorGrowth = 0.5;
  EXPECT_EQ(stabilityCurves(t, loose).front().breaksAt, 3);
  loose.fpMax = 1.0;
  EXPECT_EQ(stabilityCurves(t, loose).front().breaksAt, -1);
  EXPECT_THAT(stabilityMarkdown(stabilityCurves(t, loose), loose), HasSubstr("| holds |"));
}

TEST(StabilitySummary, SmallerIsHarderForGapsAndOtherParametersSplitCurves) {
  ResultTable t;
  for (double distance : {0.0, 1000.0}) {
    for (double gap : {0.001, 0.01, 0.1}) {
      const std::string scene = fmt::format("stress-slab.distance_m={}.gap_m={}", distance, gap);
      // Out of range output at the smallest gap, 1 km out only.
      t.add(row(scene, 0.1, 1e-6, "d32f", distance > 0.0 && gap < 0.005 ? 3.0 : 0.0));
    }
  }
  const auto curves = stabilityCurves(t, StabilityLimits{});
  // Two gap curves (one per distance) and three distance curves (one per gap); curves name the
  // other axes that are not at their usual value (the fallback, distance 0 and gap 0.01).
  ASSERT_EQ(curves.size(), 5u);
  int gapCurves = 0;
  for (const auto& c : curves) {
    if (c.axis != "gap_m") continue;
    ++gapCurves;
    EXPECT_EQ(c.points.front().value, 0.1);  // the widest gap is the easiest
    EXPECT_EQ(c.points.back().value, 0.001);
    if (c.fixed == "distance_m=1000") {
      EXPECT_EQ(c.breaksAt, 2);
      EXPECT_THAT(c.points[2].reason, HasSubstr("3 px out of range"));
    } else {
      EXPECT_EQ(c.fixed, "");  // the others at their usual values
      EXPECT_EQ(c.breaksAt, -1);
    }
  }
  EXPECT_EQ(gapCurves, 2);
}

TEST(StabilitySummary, ScenesOfSeveralEntriesMeetOnOneCurve) {
  // The image size as rendered (the row's width and height), names that spell the same point
  // counted once, parameters left out at their fallback.
  ResultTable t;
  const auto sized = [](const std::string& scene, int w, int h, double rmse) {
    ResultRow r = row(scene, rmse, 1e-6);
    r.set("width", std::int64_t{w}).set("height", std::int64_t{h});
    return r;
  };
  t.add(sized("stress-slab.gap_m=0.01", 48, 27, 0.1));
  t.add(sized("stress-slab.thickness_m=0.01", 48, 27, 0.1));  // the same point again
  t.add(sized("stress-slab.width_px=7", 7, 27, 0.12));
  t.add(sized("stress-slab.width_px=1", 1, 27, 0.3));
  const auto curves = stabilityCurves(t, StabilityLimits{});
  ASSERT_EQ(curves.size(), 1u);
  EXPECT_EQ(curves[0].axis, "width_px");
  ASSERT_EQ(curves[0].points.size(), 3u);
  EXPECT_EQ(curves[0].points[0].value, 48.0);
  EXPECT_EQ(curves[0].points[2].value, 1.0);
  EXPECT_EQ(curves[0].breaksAt, 2);
}

TEST(StabilitySummary, FormatsAndTiersAreCurvesOfTheirOwn) {
  ResultTable t;
  for (const char* format : {"d24", "d32f"}) {
    for (double ratio : {1e2, 1e7}) t.add(row(fmt::format("stress-slab.near_far_ratio={}", ratio), 0.1, 1e-6, format));
  }
  const auto curves = stabilityCurves(t, StabilityLimits{});
  ASSERT_EQ(curves.size(), 2u);
  EXPECT_EQ(curves[0].format, "d24");
  EXPECT_EQ(curves[1].format, "d32f");
}

TEST(StabilitySummary, AFormatBreaksWhereItCostsMoreThanTheReferenceFormat) {
  // The same setting in linear depth and in D24: D24 costs 0.008 more at 400 m, past 0.005,
  // while the error itself grew by less than 0.05 in both.
  ResultTable t;
  const double linear[] = {0.08, 0.085, 0.084}, d24[] = {0.08, 0.087, 0.092};
  const double views[] = {1, 100, 400};
  for (int i = 0; i < 3; ++i) {
    const std::string scene = fmt::format("stress-slab.view_m={}", views[i]);
    ResultRow a = row(scene, linear[i], 1e-6, "linear");
    a.set("setting", std::string("dx11"));
    t.add(a);
    ResultRow b = row(scene, d24[i], 1e-6, "d24");
    b.set("setting", std::string("dx11 depth_format=d24"));
    t.add(b);
  }
  const auto curves = stabilityCurves(t, StabilityLimits{});
  ASSERT_EQ(curves.size(), 2u);
  for (const auto& c : curves) {
    if (c.format == "linear") {
      EXPECT_EQ(c.breaksAt, -1);
      EXPECT_EQ(c.points[2].formatCost, 0.0);
    } else {
      EXPECT_EQ(c.format, "d24");
      EXPECT_EQ(c.breaksAt, 2);
      EXPECT_NEAR(c.points[2].formatCost, 0.008, 1e-12);
      EXPECT_THAT(c.points[2].reason, HasSubstr("format +0.008 > 0.005"));
    }
  }
  // The table per tier and format.
  EXPECT_THAT(stabilityMarkdown(curves, StabilityLimits{}),
              HasSubstr("| family | axis | other parameters | dx11 d24 | dx11 linear |\n|---|---|---|---|---|\n"
                        "| slab | view_m |  | 400 (format) | holds |"));
}

TEST(StabilitySummary, FilesOnlyForStressSweeps) {
  testing::TempDir dir;
  ResultTable t;
  t.add(row("stress-grazing.angle_deg=0", 0.1, 1e-6));
  t.add(row("stress-grazing.angle_deg=89", 0.3, 1e-6));
  writeStabilityOutputs(t, StabilityLimits{}, dir.path());
  std::ifstream csv(dir.path() / "stability.csv"), md(dir.path() / "stability_summary.md");
  std::stringstream csvText, mdText;
  csvText << csv.rdbuf();
  mdText << md.rdbuf();
  EXPECT_THAT(csvText.str(), HasSubstr("breaking_point"));
  EXPECT_THAT(csvText.str(), HasSubstr("angle_deg"));
  EXPECT_THAT(mdText.str(), HasSubstr("| ao | dx11 | d24 | grazing | angle_deg |  | 0 .. 89 | 89 |"));
  ResultTable none;
  none.add(row("cornell-box", 0.1, 1e-6));
  writeStabilityOutputs(none, StabilityLimits{}, dir.path());
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "stability.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "stability_summary.md"));
}

TEST(StabilityColumns, OutOfRangeCountReadsTheRow) {
  EXPECT_EQ(outOfRangeCount(row("stress-slab", 0.1, 0.0, "d24", 7.0)), 7);
  EXPECT_EQ(outOfRangeCount(ResultRow{}), 0);  // rows stored before the column: none counted
}

}  // namespace
}  // namespace fxt::stability_summary_test
