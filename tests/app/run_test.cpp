// The README's main job, `fxtruth run`, end to end at a small resolution.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

#include "support/run_binary.h"

namespace fxt::run_test {
namespace {

using ::testing::HasSubstr;

// results.csv as rows of column -> text (no quoted commas in the columns read here).
std::vector<std::map<std::string, std::string>> readCsv(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream header(line);
  for (std::string c; std::getline(header, c, ',');) names.push_back(c);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::map<std::string, std::string> row;
    std::stringstream cells(line);
    std::string c;
    for (std::size_t i = 0; i < names.size() && std::getline(cells, c, ','); ++i) row[names[i]] = c;
    rows.push_back(row);
  }
  return rows;
}

TEST(RunVerb, PrintsTheTableWritesResultsAndReusesTheCache) {
  testing::TempDir dir;
  const std::string args = "run --resolution 64 36 --no-images -o " + dir.path().string();
  const auto [code, out] = testing::runFxtruth(dir, args);
  ASSERT_EQ(code, 0) << out;
  EXPECT_THAT(out, HasSubstr("| scene"));
  EXPECT_THAT(out, HasSubstr("RMSE"));
  EXPECT_THAT(out, HasSubstr("FLIP"));
  for (const char* f : {"results.csv", "results_long.csv", "results_ao.csv", "results_motion_blur.csv",
                        "results.json", "run.json", "pareto.csv", "summary.md"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  }
  const auto rows = readCsv(dir / "results.csv");
  std::map<std::string, int> effects;
  // Both seed tiers at every AO radius of every AO scene; after the best global gain/offset
  // fit (the shared calibration of the seed's falloff, which dominates the raw RMSE against
  // true hemisphere AO; see bench/README.md), DX11's error is the lower one on average.
  double dx11 = 0.0, currentGen = 0.0;
  int pairs = 0;
  std::map<std::string, double> fitOf;
  for (const auto& r : rows) {
    ++effects[r.at("scene") + "/" + r.at("effect")];
    if (r.at("effect") == "ao" && (r.at("setting") == "dx11" || r.at("setting") == "current-gen")) {
      fitOf[r.at("scene") + "@" + r.at("radius") + "/" + r.at("setting")] = std::stod(r.at("all.affine_rmse"));
    }
  }
  for (const auto& [key, fit] : fitOf) {
    if (key.size() > 5 && key.substr(key.size() - 5) == "/dx11") {
      const std::string base = key.substr(0, key.size() - 5);
      ASSERT_TRUE(fitOf.count(base + "/current-gen")) << base;
      dx11 += fit;
      currentGen += fitOf[base + "/current-gen"];
      ++pairs;
    }
  }
  EXPECT_GE(pairs, 12);
  EXPECT_LT(dx11, currentGen) << "mean fit RMSE dx11 " << dx11 / pairs << " vs current-gen " << currentGen / pairs;
  EXPECT_EQ(effects["floor-wall/motion_blur"], 0) << "floor-wall asks only for AO";
  EXPECT_GT(effects["floor-wall/ao"], 0);
  EXPECT_GT(effects["cornell-box/motion_blur"], 0);

  // The same run again: every ground truth and every comparison comes from the store.
  const auto [code2, out2] = testing::runFxtruth(dir, args);
  ASSERT_EQ(code2, 0) << out2;
  EXPECT_THAT(out2, HasSubstr("(0 computed"));
  EXPECT_THAT(out2, HasSubstr("ground truth 0 computed"));

  // -q (before or after the verb) prints nothing but errors.
  const auto [code3, out3] = testing::runFxtruth(dir, args + " -q");
  ASSERT_EQ(code3, 0) << out3;
  EXPECT_EQ(out3, "");
}

}  // namespace
}  // namespace fxt::run_test
