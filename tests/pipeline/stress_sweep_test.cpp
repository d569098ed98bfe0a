// Stress scenes end to end through the binary: every family over both ends of every axis, both
// tiers and the production formats, runs to exit 0 (a non-finite shader output would stop it,
// exit 2) with no output out of range, no non-finite double twin or truth, and a breaking-point
// summary; and the gate fails an output out of range even when every tolerance allows it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

#include "scenes/stress_scene.h"
#include "support/run_binary.h"
#include "support/temp_dir.h"

namespace fxt::stress_sweep_test {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using nlohmann::json;

std::string readText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Each family's parameters at both ends (image sizes at their small end only: the large one
// is just a large image), exposure only where something moves.
json everyAxis() {
  json scenes = json::array();
  for (const StressFamily& family : stressFamilies()) {
    for (const StressParameter& p : family.parameters) {
      if (p.name == "exposure" && !family.motionBlur) continue;
      json values = p.integer ? json::array({p.min, p.min + 2}) : json::array({p.min, p.max});
      scenes.push_back({{"stress", family.name}, {p.name, values}});
    }
  }
  return scenes;
}

TEST(StressSweep, EveryOutputIsFiniteAndInRangeOverEveryAxis) {
  testing::TempDir dir;
  const json spec = {
      {"name", "stress-axes"},
      {"scenes", everyAxis()},
      {"resolution", {24, 14}},
      {"truth",
       {{"ao", {{"target_stderr", 0.05}, {"max_samples", 64}, {"heightfield", false}}},
        {"motion_blur", {{"target_stderr", 0.05}, {"max_samples", 64}}}}},
      {"ao", json::array({{{"tier", "current-gen"}},
                          {{"tier", "dx11"}, {"depth_format", "d24"}},
                          {{"tier", "dx11"}, {"depth_format", "d32f"}, {"reversed_z", true}, {"normal_encoding", "oct8"}},
                          {{"tier", "current-gen"}, {"depth_format", "d32f"}}})},
      {"motion_blur", json::array({{{"tier", "current-gen"}, {"velocity_encoding", "unorm8"}},
                                   {{"tier", "dx11"}},
                                   {{"tier", "dx11"}, {"velocity_encoding", "unorm16"}}})},
      {"timing_repeats", 1}};
  const fs::path specFile = dir.write("axes.sweep.json", spec.dump(1));
  const auto r = testing::runFxtruth(dir, "-q sweep " + specFile.string() + " -o " + (dir / "out").string() +
                                              " --cache " + (dir / "cache").string() + " --no-images");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const json results = json::parse(readText(dir / "out" / "results.json"));
  int rows = 0;
  for (const json& row : results["rows"]) {
    ++rows;
    const std::string what = row["scene"].get<std::string>() + " " + row["setting"].get<std::string>();
    EXPECT_EQ(row["output.out_of_range"], 0) << what;
    EXPECT_EQ(row["fp.nonfinite"], 0) << what;
    EXPECT_EQ(row["gt.nonfinite"], 0) << what;
    ASSERT_TRUE(row["fp.max"].is_number()) << what;
    EXPECT_GE(row["fp.max"].get<double>(), 0.0) << what;
  }
  EXPECT_GT(rows, 100);
  EXPECT_THAT(readText(dir / "out" / "stability_summary.md"), HasSubstr("| ao | dx11 | d24 | slab | gap_m |"));
  EXPECT_THAT(readText(dir / "out" / "stability.csv"), HasSubstr("speed_px"));
}

TEST(StressSweep, OutOfRangeOutputFailsTheGateWhateverTheTolerances) {
  testing::TempDir dir;
  const fs::path spec = dir.write("g.sweep.json", R"({"name": "g", "scenes": ["stress-coplanar"], "resolution": [24, 14],
    "truth": {"ao": {"target_stderr": 0.05, "max_samples": 64, "heightfield": false}},
    "ao": [{"tier": "dx11"}], "timing_repeats": 1})");
  // Tolerances nothing short of a broken output can fail.
  const fs::path loose = dir.write("loose.json", R"({"rules": [{"mask": "*",
    "truth": {"rmse": {"fail_abs": 10}},
    "output": {"changed_pixels": {"fail_abs": 10}, "max_diff": {"fail_abs": 10}, "mean_diff": {"fail_abs": 10}}}]})");
  const std::string cache = " --cache " + (dir / "cache").string();
  auto r = testing::runFxtruth(dir, "-q baseline create " + spec.string() + " -b " + (dir / "base").string() + " -o " +
                                        (dir / "out-base").string() + cache);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  fs::copy(fs::path(FXTRUTH_SOURCE_DIR) / "shaders", dir / "shaders", fs::copy_options::recursive);
  const fs::path gather = dir / "shaders" / "ao" / "ao_gather.comp";
  std::string text = readText(gather);
  const std::string find = "precise float visibility = clamp(1.0 - pc.c.aoScale * sum, 0.0, 1.0);";
  ASSERT_NE(text.find(find), std::string::npos) << "the gather's output line moved: update this test";
  const std::string gate = " gate -b " + (dir / "base").string() + " --tolerances " + loose.string() + cache;
  // The copy as it is passes under these tolerances...
  r = testing::runFxtruth(dir, "--shaders " + (dir / "shaders").string() + gate + " -o " + (dir / "gate-same").string());
  EXPECT_EQ(r.exitCode, 0) << r.output;
  // ...and fails once V may pass 1 by a thousandth.
  text.replace(text.find(find), find.size(), "precise float visibility = clamp(1.0 - pc.c.aoScale * sum, 0.0, 1.0) + 0.001;");
  std::ofstream(gather, std::ios::binary) << text;
  r = testing::runFxtruth(dir, "--shaders " + (dir / "shaders").string() + gate + " -o " + (dir / "gate-edit").string());
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_THAT(r.output + readText(dir / "gate-edit" / "summary.md"), HasSubstr("out_of_range"));
}

}  // namespace
}  // namespace fxt::stress_sweep_test
