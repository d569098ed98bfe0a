// The store through the real `fxtruth sweep`: an edited row is recomputed, not reported; many
// processes on one folder all succeed and agree with one; a full disk fails the run without
// leaving partial files; absurd jobs are refused up front (exit 2) with their estimate.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <map>

#include "support/run_binary.h"

namespace fxt::store_cli_test {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using nlohmann::json;

constexpr const char* kTinySpec = R"({
  "name": "tiny",
  "scenes": ["cornell-box"],
  "resolution": [32, 18],
  "truth": {"ao": {"max_samples": 64, "target_stderr": 0.05, "heightfield": false},
            "motion_blur": {"max_samples": 64, "target_stderr": 0.05}},
  "ao": [{"tier": ["current-gen", "dx11"], "radius": 0.5}],
  "motion_blur": [{"tier": ["current-gen", "dx11"]}]
})";

// The shell command `runFxtruth` runs, with `prefix` (shell statements) before it.
std::string command(const testing::TempDir& dir, const std::string& args, const std::string& prefix = "") {
  return prefix + " XDG_CACHE_HOME=" + (dir / "xdg-cache").string() + " " + FXTRUTH_BINARY + " " + args + " 2>&1";
}

testing::CommandResult finish(FILE* pipe) {
  testing::CommandResult r;
  std::array<char, 4096> buf;
  while (std::fgets(buf.data(), buf.size(), pipe)) r.output += buf.data();
  const int status = ::pclose(pipe);
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

testing::CommandResult runShell(const std::string& cmd) {
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return {};
  return finish(pipe);
}

std::vector<std::string> temporaries(const fs::path& dir) {
  std::vector<std::string> found;
  if (!fs::exists(dir)) return found;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.path().filename().string().find(".tmp") != std::string::npos) found.push_back(e.path().string());
  }
  return found;
}

// results.json's rows (a list, or the "rows" of an object) as effect/taps -> row: each tier of
// the tiny spec has its own tap count.
std::map<std::string, json> resultRows(const fs::path& out) {
  std::ifstream in(out / "results.json");
  const json doc = json::parse(in);
  const json& rows = doc.is_object() ? doc.at("rows") : doc;
  std::map<std::string, json> bySetting;
  for (const auto& r : rows) bySetting[r.at("effect").get<std::string>() + "/" + r.at("taps").dump()] = r;
  return bySetting;
}

// The columns that say how wrong a shader is (every mask's metrics), not how long it took or
// who computed the truth.
bool isMetric(const std::string& column) {
  for (const char* prefix : {"all.", "edges.", "moving.", "static.", "screen_limit.", "shader_vs_heightfield.",
                             "decomposition."}) {
    if (column.rfind(prefix, 0) == 0) return true;
  }
  return false;
}

TEST(StoreCli, AnEditedRowIsRecomputedNotReported) {
  testing::TempDir dir;
  const fs::path spec = dir.write("tiny.sweep.json", kTinySpec);
  // Not -q: the run's closing line says what was computed and what reused.
  const std::string args = "sweep " + spec.string() + " --no-images -o " + (dir / "out").string();
  const auto first = testing::runFxtruth(dir, args);
  ASSERT_EQ(first.exitCode, 0) << first.output;
  const double rmse = resultRows(dir / "out").at("ao/9").at("all.rmse").get<double>();

  fs::path edited;
  for (const auto& e : fs::directory_iterator(dir / "out/cache/rows")) {
    json j;
    std::ifstream(e.path()) >> j;
    std::map<std::string, json> cells;
    for (const auto& cell : j["row"]) cells[cell[0]] = cell[1];
    // Stored rows hold what was computed (the runner adds who they are about): an AO row has a
    // radius; the DX11 tier has 9 taps.
    if (!cells.count("radius") || cells["taps"] != 9) continue;
    for (auto& cell : j["row"]) {
      if (cell[0] == "all.rmse") cell[1] = cell[1].get<double>() / 2;
    }
    std::ofstream(e.path()) << j.dump();
    edited = e.path();
  }
  ASSERT_FALSE(edited.empty());
  const auto second = testing::runFxtruth(dir, args);
  ASSERT_EQ(second.exitCode, 0) << second.output;
  EXPECT_THAT(second.output, HasSubstr(edited.string()));  // the warning names the file
  EXPECT_THAT(second.output, HasSubstr("(1 computed, 3 reused)"));
  EXPECT_EQ(resultRows(dir / "out").at("ao/9").at("all.rmse").get<double>(), rmse);

  // A truncated truth entry: the plan no longer calls it cached.
  for (const auto& e : fs::recursive_directory_iterator(dir / "out/cache")) {
    if (e.path().extension() == ".exr") fs::resize_file(e.path(), fs::file_size(e.path()) / 2);
  }
  const auto plan = testing::runFxtruth(dir, "sweep " + spec.string() + " --dry-run -o " + (dir / "out").string());
  ASSERT_EQ(plan.exitCode, 0) << plan.output;
  EXPECT_THAT(plan.output, ::testing::Not(HasSubstr("cached")));
  EXPECT_THAT(plan.output, ::testing::ContainsRegex("truth ao r=0.5 +to run"));
  EXPECT_THAT(plan.output, ::testing::ContainsRegex("truth mb +to run"));
}

TEST(StoreCli, ConcurrentSweepsOnOneFolderAllSucceedAndAgreeWithOne) {
  testing::TempDir dir;
  const fs::path spec = dir.write("tiny.sweep.json", kTinySpec);
  const auto alone = testing::runFxtruth(dir, "-q sweep " + spec.string() + " --no-images -o " + (dir / "alone").string());
  ASSERT_EQ(alone.exitCode, 0) << alone.output;

  // Started together on one output folder and one store: they race for the same truth
  // entries, rows and tables.
  constexpr int kProcesses = 5;
  std::vector<FILE*> running;
  for (int i = 0; i < kProcesses; ++i) {
    running.push_back(::popen(command(dir, "-q sweep " + spec.string() + " --no-images -o " + (dir / "shared").string()).c_str(), "r"));
    ASSERT_NE(running.back(), nullptr);
  }
  for (FILE* p : running) {
    const auto r = finish(p);
    EXPECT_EQ(r.exitCode, 0) << r.output;
  }
  EXPECT_THAT(temporaries(dir / "shared"), ::testing::IsEmpty());

  const auto one = resultRows(dir / "alone");
  const auto many = resultRows(dir / "shared");
  ASSERT_EQ(one.size(), 4u);
  ASSERT_EQ(many.size(), one.size());
  int compared = 0;
  for (const auto& [setting, row] : one) {
    for (const auto& [column, value] : row.items()) {
      if (!isMetric(column)) continue;
      EXPECT_EQ(many.at(setting).at(column), value) << setting << " " << column;
      ++compared;
    }
  }
  EXPECT_GT(compared, 100);
}

TEST(StoreCli, AFullDiskFailsTheRunAndLeavesNothingPartial) {
  testing::TempDir dir;
  const fs::path spec = dir.write("tiny.sweep.json", kTinySpec);
  // No file may grow past 2 KiB (4 blocks of 512 bytes), as on a full disk; with SIGXFSZ
  // ignored, write() fails with EFBIG.
  const auto r = runShell(command(dir, "-q sweep " + spec.string() + " --no-images -o " + (dir / "out").string(),
                                  "trap '' XFSZ; ulimit -f 4;"));
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("File too large"));
  EXPECT_THAT(r.output, HasSubstr((dir / "out").string()));  // names the file it could not write
  EXPECT_THAT(temporaries(dir / "out"), ::testing::IsEmpty());
  EXPECT_FALSE(fs::exists(dir / "out/results.csv"));
  // What the store does hold verifies: the next run, with room, reuses or recomputes it.
  const auto again = testing::runFxtruth(dir, "-q sweep " + spec.string() + " --no-images -o " + (dir / "out").string());
  EXPECT_EQ(again.exitCode, 0) << again.output;
  EXPECT_THAT(again.output, ::testing::Not(HasSubstr("damaged")));
}

TEST(StoreCli, TheLargestResolutionIsRefusedUpFrontWithItsEstimate) {
  testing::TempDir dir;
  const fs::path spec = dir.write("big.sweep.json", R"({
    "scenes": ["cornell-box"], "resolution": [16384, 16384],
    "ao": [{"tier": "dx11"}], "motion_blur": [{"tier": "dx11"}]})");
  const auto sweep = testing::runFxtruth(dir, "-q sweep " + spec.string() + " -o " + (dir / "out").string(),
                                         "FXTRUTH_MEMORY_BUDGET=2G");
  EXPECT_EQ(sweep.exitCode, 2) << sweep.output;
  EXPECT_THAT(sweep.output, HasSubstr("at 16384x16384 needs about"));
  EXPECT_THAT(sweep.output, HasSubstr("GiB"));
  EXPECT_THAT(sweep.output, HasSubstr("FXTRUTH_MEMORY_BUDGET=2G"));
  const auto gbuffer = testing::runFxtruth(
      dir, "-q gbuffer floor-wall --resolution 16384 16384 -o " + (dir / "gb").string(), "FXTRUTH_MEMORY_BUDGET=2G");
  EXPECT_EQ(gbuffer.exitCode, 2) << gbuffer.output;
  EXPECT_THAT(gbuffer.output, HasSubstr("G-buffer at 16384x16384 needs about 14.0 GiB"));
}

TEST(StoreCli, AGridOfABillionSettingsIsRefusedBeforeExpanding) {
  testing::TempDir dir;
  std::string axis;
  for (int i = 1; i <= 1000; ++i) axis += (i > 1 ? "," : "") + std::to_string(i);
  const fs::path spec = dir.write(
      "huge.sweep.json",
      R"({"scenes": ["floor-wall"], "ao": [{"taps": [)" + axis + R"(], "intensity": [)" + axis + R"(], "bias": [)" + axis + "]}]}");
  const auto r = testing::runFxtruth(dir, "sweep " + spec.string() + " --dry-run -o " + (dir / "out").string());
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("ao[0]: the grid of 1000 bias x 1000 intensity x 1000 taps expands to 1000000000 settings"));
}

}  // namespace
}  // namespace fxt::store_cli_test
