// The store under damage, through the sweep runner: an edited row, a truncated truth entry and
// an edited one are each found (by the plan too) and recomputed, and the results are those of
// the undamaged run, never the edited numbers.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <map>

#include "core/image_io.h"
#include "core/progress.h"
#include "pipeline/sweep_runner.h"
#include "support/temp_dir.h"

namespace fxt::store_test {
namespace {

namespace fs = std::filesystem;

SweepSpec tinySpec() {
  return parseSweepSpec(R"({
    "scenes": ["cornell-box"],
    "resolution": [32, 18],
    "truth": {"ao": {"max_samples": 64, "target_stderr": 0.05, "heightfield": false},
              "motion_blur": {"max_samples": 64, "target_stderr": 0.05}},
    "ao": [{"tier": ["current-gen", "dx11"], "radius": 0.5}],
    "motion_blur": [{"tier": ["current-gen", "dx11"]}]
  })", "tiny.sweep.json");
}

// Rows told apart by effect and taps (each tier has its own count), not by label wording.
std::map<std::string, double> rmseBySetting(const SweepOutcome& o) {
  std::map<std::string, double> out;
  for (const auto& r : o.rows.rows()) out[r.text("effect") + "/" + r.text("taps")] = *r.number("all.rmse");
  return out;
}

// How many plan steps whose job starts with `job` have `status`.
int stepsWith(const SweepSpec& spec, const RunOptions& options, const std::string& job, const std::string& status) {
  int n = 0;
  for (const auto& step : planSweep(spec, options)) n += step.job.rfind(job, 0) == 0 && step.status == status;
  return n;
}

// The cache's truth entry of `kind` ("ao" or "mb").
fs::path truthEntry(const fs::path& cache, const std::string& kind) {
  for (const auto& e : fs::recursive_directory_iterator(cache)) {
    if (e.path().extension() != ".exr") continue;
    // The store also keeps each row's shader output (cache/outputs): those have no truth kind.
    const auto meta = readExr(e.path()).metadata();
    if (const auto it = meta.find("kind"); it != meta.end() && it->second == kind) return e.path();
  }
  return {};
}

TEST(Store, DamagedRowsAndTruthEntriesAreFoundAndRecomputed) {
  Progress::setQuiet(true);
  testing::TempDir dir;
  const SweepSpec spec = tinySpec();
  RunOptions options;
  options.output = dir / "out";
  options.cache = dir / "cache";
  options.images = false;
  const SweepOutcome first = runSweep(spec, options);
  ASSERT_EQ(first.rowsComputed, 4);
  const auto expected = rmseBySetting(first);

  // A row whose all.rmse was halved by hand.
  std::size_t edited = 0;
  for (const auto& e : fs::directory_iterator(options.cache / "rows")) {
    nlohmann::json j;
    std::ifstream(e.path()) >> j;
    std::map<std::string, nlohmann::json> cells;
    for (const auto& cell : j["row"]) cells[cell[0]] = cell[1];
    // Stored rows hold what was computed (the runner adds who they are about): an AO row has a
    // radius; the DX11 tier has 9 taps.
    if (!cells.count("radius") || cells["taps"] != 9) continue;
    for (auto& cell : j["row"]) {
      if (cell[0] == "all.rmse") cell[1] = cell[1].get<double>() / 2;
    }
    std::ofstream(e.path()) << j.dump();
    ++edited;
  }
  ASSERT_EQ(edited, 1u);
  EXPECT_EQ(stepsWith(spec, options, "shade+compare", "to run"), 1);
  EXPECT_EQ(stepsWith(spec, options, "shade+compare", "stored"), 3);
  const SweepOutcome second = runSweep(spec, options);
  EXPECT_EQ(second.rowsComputed, 1);
  EXPECT_EQ(second.rowsReused, 3);
  EXPECT_EQ(rmseBySetting(second), expected);

  // A truncated AO truth entry and an edited motion-blur one (a valid EXR with one pixel
  // changed after its checksum): the plan says "to run", the run recomputes both.
  const fs::path ao = truthEntry(options.cache, "ao");
  const fs::path mb = truthEntry(options.cache, "mb");
  ASSERT_FALSE(ao.empty());
  ASSERT_FALSE(mb.empty());
  fs::resize_file(ao, fs::file_size(ao) / 2);
  Image image = readExr(mb);
  const float original = image.channel("mb.R")[7];
  image.channel("mb.R")[7] += 0.25f;
  writeExr(image, mb);
  EXPECT_EQ(stepsWith(spec, options, "truth ao", "to run"), 1);
  EXPECT_EQ(stepsWith(spec, options, "truth mb", "to run"), 1);
  const SweepOutcome third = runSweep(spec, options);
  EXPECT_EQ(third.truthComputed, 2);
  EXPECT_EQ(third.truthReused, 0);
  // Recomputed to the same bits, so the stored rows (keyed by the truth) still hold.
  EXPECT_EQ(rmseBySetting(third), expected);
  EXPECT_EQ(readExr(mb).channel("mb.R")[7], original);
  EXPECT_EQ(stepsWith(spec, options, "truth ao", "cached"), 1);
  EXPECT_EQ(stepsWith(spec, options, "truth mb", "cached"), 1);
}

}  // namespace
}  // namespace fxt::store_test
