// A sweep end to end at a tiny resolution: the plan asks only for what scenes want, the store
// answers a second run completely, and an interrupted run redoes only what is missing.
#include "pipeline/sweep_runner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "core/error.h"
#include "core/progress.h"
#include "groundtruth/gt_cache.h"
#include "groundtruth/mb_truth.h"
#include "scenes/scene_library.h"
#include "support/temp_dir.h"

namespace fxt::sweep_test {
namespace {

SweepSpec smallSpec() {
  SweepSpec spec = parseSweepSpec(R"({
    "scenes": ["floor-wall", "cornell-box"],
    "resolution": [48, 27],
    "truth": {"ao": {"max_samples": 128, "target_stderr": 0.02},
              "motion_blur": {"max_samples": 128, "target_stderr": 0.02}},
    "ao": [{"tier": ["current-gen", "dx11"], "radius": 0.5}],
    "motion_blur": [{"tier": ["current-gen", "dx11"]}]
  })", "small.sweep.json");
  return spec;
}

std::size_t countFiles(const std::filesystem::path& dir, const std::string& ext) {
  std::size_t n = 0;
  if (!std::filesystem::exists(dir)) return 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    n += e.is_regular_file() && e.path().extension() == ext;
  }
  return n;
}

TEST(Sweep, RunsOnlyTheEffectsEachSceneAsksForAndReusesTheStore) {
  Progress::setQuiet(true);
  testing::TempDir dir;
  const SweepSpec spec = smallSpec();
  RunOptions options;
  options.output = dir / "out";
  options.cache = dir / "cache";
  options.images = false;

  // The plan: floor-wall asks only for AO, so it has no motion-blur truth or shader step.
  for (const auto& step : planSweep(spec, options)) {
    if (step.scene == "floor-wall") {
      EXPECT_EQ(step.job.find("motion_blur"), std::string::npos) << step.job;
      EXPECT_NE(step.job, "truth mb");
    }
    if (step.job.rfind("truth", 0) == 0) {
      EXPECT_EQ(step.status, "to run") << step.job;
    }
  }

  const SweepOutcome first = runSweep(spec, options);
  std::multiset<std::string> kinds;
  for (const auto& row : first.rows.rows()) {
    kinds.insert(row.text("scene") + "/" + row.text("effect"));
    EXPECT_TRUE(row.number("all.rmse").has_value());
    EXPECT_TRUE(std::isfinite(*row.number("all.rmse")));
    EXPECT_TRUE(row.number("ms").has_value());
    EXPECT_FALSE(row.text("version.device").empty());
  }
  EXPECT_EQ(kinds.count("floor-wall/ao"), 2u);
  EXPECT_EQ(kinds.count("floor-wall/motion_blur"), 0u);
  EXPECT_EQ(kinds.count("cornell-box/ao"), 2u);
  EXPECT_EQ(kinds.count("cornell-box/motion_blur"), 2u);
  EXPECT_EQ(first.rowsComputed, 6);
  // AO truth + height field for both scenes, motion-blur truth for the box only.
  EXPECT_EQ(first.truthComputed, 5);
  Scene floorWall = loadScene("floor-wall");
  floorWall.resolution = {48, 27};
  EXPECT_FALSE(GroundTruthCache(options.cache).contains(mbTruthKey(floorWall, spec.mbTruths.front())));
  EXPECT_TRUE(std::filesystem::exists(options.output / "results.csv"));
  EXPECT_TRUE(std::filesystem::exists(options.output / "summary.md"));

  // A second identical run recomputes no ground truth and no comparison.
  const SweepOutcome second = runSweep(spec, options);
  EXPECT_EQ(second.truthComputed, 0);
  EXPECT_EQ(second.rowsComputed, 0);
  EXPECT_EQ(second.rowsReused, 6);
  ASSERT_EQ(second.rows.rows().size(), first.rows.rows().size());
  for (std::size_t i = 0; i < first.rows.rows().size(); ++i) {
    EXPECT_EQ(first.rows.rows()[i].number("all.rmse"), second.rows.rows()[i].number("all.rmse"));
  }
  for (const auto& step : planSweep(spec, options)) {
    if (step.job != "gbuffer" && step.job != "-") {
      EXPECT_TRUE(step.status == "cached" || step.status == "stored") << step.job << ": " << step.status;
    }
  }

  // An interrupted run (rows lost) resumes: only the missing comparisons run again.
  const auto rows = options.cache / "rows";
  std::size_t removed = 0;
  for (const auto& e : std::filesystem::directory_iterator(rows)) {
    if (removed < 2) {
      std::filesystem::remove(e.path());
      ++removed;
    }
  }
  const SweepOutcome third = runSweep(spec, options);
  EXPECT_EQ(third.rowsComputed, 2);
  EXPECT_EQ(third.truthComputed, 0);
  EXPECT_EQ(countFiles(rows, ".json"), 6u);
}

// Two labels of one setting share a row key: the second reuses the first's row even when it
// comes right after it, while the first is still being finished on its own thread.
TEST(Sweep, ARowRightAfterOneOfTheSameKeyReusesIt) {
  Progress::setQuiet(true);
  testing::TempDir dir;
  const SweepSpec spec = parseSweepSpec(R"({
    "scenes": ["floor-wall"],
    "resolution": [48, 27],
    "truth": {"ao": {"max_samples": 128, "target_stderr": 0.02, "heightfield": false}},
    "ao": [{"tier": "dx11", "radius": 0.5}, {"tier": "dx11", "taps": 9, "radius": 0.5}]
  })", "dup.sweep.json");
  RunOptions options;
  options.output = dir / "out";
  options.cache = dir / "cache";
  options.images = false;
  const SweepOutcome outcome = runSweep(spec, options);
  ASSERT_EQ(outcome.rows.rows().size(), 2u);
  EXPECT_EQ(outcome.rows.rows()[0].text("row_key"), outcome.rows.rows()[1].text("row_key"));
  EXPECT_EQ(outcome.rowsComputed, 1);
  EXPECT_EQ(outcome.rowsReused, 1);
  EXPECT_NE(outcome.rows.rows()[0].text("setting"), outcome.rows.rows()[1].text("setting"));
}

TEST(Sweep, TablesAreTidyAndSelfDescribing) {
  Progress::setQuiet(true);
  testing::TempDir dir;
  SweepSpec spec = parseSweepSpec(R"({
    "scenes": ["floor-wall", "cornell-box"],
    "resolution": [40, 24],
    "truth": {"ao": {"max_samples": 128, "target_stderr": [0.04, 0.02]},
              "motion_blur": {"max_samples": 128, "target_stderr": 0.02}},
    "ao": [{"tier": ["current-gen", "dx11"], "radius": 0.5},
           {"tier": "dx11", "radius": 0.5, "pixel_clamp": 12, "spiral_turns": 3}],
    "motion_blur": [{"tier": ["current-gen", "dx11"]}, {"tier": "dx11", "tile_size": 9}],
    "timing_repeats": 2
  })", "tidy.sweep.json");
  RunOptions options;
  options.output = dir / "out";
  options.cache = dir / "cache";
  options.images = false;
  options.commandLine = {"fxtruth", "sweep", "tidy.sweep.json"};
  const SweepOutcome outcome = runSweep(spec, options);
  // 3 AO settings x 2 budgets x 2 scenes, 3 motion-blur settings on the box.
  EXPECT_EQ(outcome.rows.rows().size(), 15u);
  std::set<std::string> budgets;
  for (const auto& r : outcome.rows.rows()) {
    if (r.text("effect") == "ao") budgets.insert(r.text("gt.target_stderr"));
    EXPECT_EQ(r.text("timing_repeats"), "2");
    EXPECT_LE(*r.number("ms.min"), *r.number("ms"));
    EXPECT_LE(*r.number("ms"), *r.number("ms.max"));
    EXPECT_GT(*r.number("gt.rays"), 0.0) << r.text("setting");
  }
  EXPECT_EQ(budgets, (std::set<std::string>{"0.04", "0.02"}));
  const std::string cmd = std::string(FXTRUTH_PYTHON) + " " + FXTRUTH_CHECK_TABLES + " " +
                          (dir / "out").string() + " 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string said;
  char buf[512];
  while (std::fgets(buf, sizeof buf, pipe)) said += buf;
  EXPECT_EQ(::pclose(pipe), 0) << said << "(run `bash tools/bootstrap.sh --tests` for the venv with pandas)";
  EXPECT_NE(said.find("check_tables: ok"), std::string::npos) << said;
}

TEST(Sweep, APlanWithNoRowsIsAnError) {
  Progress::setQuiet(true);
  testing::TempDir dir;
  RunOptions options;
  options.output = dir / "out";
  options.cache = dir / "cache";
  // floor-wall asks only for AO; the spec has only motion-blur settings.
  const SweepSpec spec = parseSweepSpec(R"({"scenes": ["floor-wall"], "motion_blur": [{}]})", "e.sweep.json");
  try {
    (void)runSweep(spec, options);
    FAIL() << "an empty plan ran";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no rows"), std::string::npos) << e.what();
  }
}

TEST(SweepSpec, BadSpecsNameTheField) {
  auto errorOf = [](const std::string& text) {
    try {
      (void)parseSweepSpec(text, "bad.sweep.json");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(errorOf(R"({"scenes": [], "ao": [{}]})").find("bad.sweep.json: scenes"), std::string::npos);
  EXPECT_NE(errorOf(R"({"scenes": ["floor-wall"]})").find("no shader settings"), std::string::npos);
  EXPECT_NE(errorOf(R"({"scenes": ["floor-wall"], "ao": [{}], "colour": 1})").find("'colour'"), std::string::npos);
  EXPECT_NE(errorOf(R"({"scenes": ["floor-wall"], "ao": [{"taps": []}]})").find("ao[0].taps"), std::string::npos);
  EXPECT_NE(errorOf(R"({"scenes": ["floor-wall"], "ao": [{}], "truth": {"ao": {"max_samples": 1}}})")
                .find("truth.ao"),
            std::string::npos);
}

TEST(SettingGrid, ArraysExpandIntoEveryCombinationInOrder) {
  const auto grid = expandSettings(nlohmann::json::parse(R"([{"tier": ["a", "b"], "taps": [4, 8]}, {"tier": "c"}])"), "x");
  ASSERT_EQ(grid.size(), 5u);
  // Knobs in key order (JSON objects are unordered), the last key varying fastest.
  EXPECT_EQ(grid[0].label(), "a taps=4");
  EXPECT_EQ(grid[1].label(), "b taps=4");
  EXPECT_EQ(grid[2].label(), "a taps=8");
  EXPECT_EQ(grid[3].label(), "b taps=8");
  EXPECT_EQ(grid[4].label(), "c");
}

}  // namespace
}  // namespace fxt::sweep_test
