// `fxtruth truth ao`, `truth mb` and `sweep --dry-run` through the real binary, judged by what
// they print and write: the files named, the printed means recomputed from the EXRs written,
// the cache reused on a second run; the plan's jobs and what the store holds. And a sweep rerun
// with shaders that differ by one byte, or another recorded version, recomputes exactly the
// rows whose keys moved (every row: each reads the shader folder's hash) and no ground truth.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "core/image_io.h"
#include "support/run_binary.h"

namespace fxt::truth_cli_test {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;
using nlohmann::json;

// The number printed after `label` on the line that holds `lineKey`.
double printed(const std::string& output, const std::string& lineKey, const std::string& label) {
  std::istringstream in(output);
  std::string line;
  while (std::getline(in, line)) {
    if (line.find(lineKey) == std::string::npos) continue;
    const auto at = line.find(label);
    if (at == std::string::npos) continue;
    return std::stod(line.substr(at + label.size()));
  }
  ADD_FAILURE() << "no line with '" << lineKey << "' and '" << label << "' in:\n" << output;
  return std::nan("");
}

struct Means {
  double value = 0.0, stderr = 0.0, samples = 0.0;
  std::size_t pixels = 0;
};

// Means over the pixels that have a value (samples > 0), as `truth ao` reports them.
Means aoMeans(const Image& image) {
  Means m;
  auto v = image.channel("ao.V");
  auto se = image.channel("ao.stderr");
  auto n = image.channel("ao.samples");
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (n[i] == 0.0f) {
      EXPECT_TRUE(std::isnan(v[i])) << "a pixel without samples is sky: no value";
      continue;
    }
    EXPECT_TRUE(v[i] >= 0.0f && v[i] <= 1.0f) << i;
    ++m.pixels;
    m.value += v[i], m.stderr += se[i], m.samples += n[i];
  }
  m.value /= double(m.pixels), m.stderr /= double(m.pixels), m.samples /= double(m.pixels);
  return m;
}

TEST(TruthCli, TruthAoWritesEachRadiusAndPrintsItsMeansThenReusesTheCache) {
  testing::TempDir dir;
  const std::string args = "truth ao floor-wall --resolution 32 18 --radius 0.25,1 --max-samples 64 "
                           "--target-stderr 0 --heightfield -o " + (dir / "out").string();
  const auto first = testing::runFxtruth(dir, args);
  ASSERT_EQ(first.exitCode, 0) << first.output;
  double previous = 2.0;
  for (const char* r : {"0.25", "1"}) {
    SCOPED_TRACE(std::string("r = ") + r);
    const fs::path exr = dir / "out" / (std::string("floor-wall.ao.r") + r + ".exr");
    ASSERT_TRUE(fs::exists(exr)) << first.output;
    ASSERT_TRUE(fs::exists(dir / "out" / (std::string("floor-wall.ao-heightfield.r") + r + ".exr")));
    const Image image = readExr(exr);
    EXPECT_EQ(image.width(), 32);
    EXPECT_EQ(image.height(), 18);
    const Means m = aoMeans(image);
    EXPECT_GT(m.pixels, 200u) << "floor-wall is mostly floor and wall";
    const std::string key = std::string("floor-wall ao r=") + r + " ";
    EXPECT_NEAR(printed(first.output, key, "mean V "), m.value, 6e-5);
    EXPECT_NEAR(printed(first.output, key, "mean stderr "), m.stderr, 6e-6);
    EXPECT_NEAR(printed(first.output, key, "mean samples "), m.samples, 0.5);
    EXPECT_DOUBLE_EQ(m.samples, 64.0) << "no target: every pixel runs to the budget";
    // A larger radius sees more of the wall: darker on average.
    EXPECT_LT(m.value, previous);
    previous = m.value;
  }
  EXPECT_THAT(first.output, HasSubstr("floor-wall ao: "));
  EXPECT_THAT(first.output, HasSubstr(" rays in "));
  EXPECT_TRUE(fs::exists(dir / "out" / "cache"));

  const Image before = readExr(dir / "out" / "floor-wall.ao.r1.exr");
  const auto second = testing::runFxtruth(dir, args);
  ASSERT_EQ(second.exitCode, 0) << second.output;
  EXPECT_THAT(second.output, HasSubstr("floor-wall ao: from the cache (no rays traced)"));
  EXPECT_THAT(second.output, HasSubstr("floor-wall ao-heightfield: from the cache"));
  const Image after = readExr(dir / "out" / "floor-wall.ao.r1.exr");
  auto a = before.channel("ao.V"), b = after.channel("ao.V");
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(0, std::memcmp(a.data(), b.data(), a.size_bytes())) << "the cache returns the same bits";

  // A scene with sky: sky pixels have no value and stay out of the means (floor-wall shows none).
  const auto patch = dir.write("patch.scene.json", R"({"name": "patch", "effects": {"ao": {"radii": [0.5]}},
    "resolution": [32, 18], "camera": {"position": [0, 1.6, 4], "look_at": [0, 0.4, 0]},
    "objects": [{"name": "floor", "shape": "plane", "size": [2, 2]},
                {"name": "box", "shape": "box", "size": [0.5, 0.5, 0.5], "transform": {"translation": [0, 0.25, 0]}}]})");
  const auto sky = testing::runFxtruth(dir, "truth ao " + patch.string() + " --max-samples 32 --target-stderr 0 -o " +
                                                (dir / "sky").string());
  ASSERT_EQ(sky.exitCode, 0) << sky.output;
  const Means withSky = aoMeans(readExr(dir / "sky" / "patch.ao.r0.5.exr"));
  EXPECT_GT(withSky.pixels, 20u);
  EXPECT_LT(withSky.pixels, 32u * 18u / 2u) << "most of the frame is sky";
  EXPECT_NEAR(printed(sky.output, "patch ao r=0.5 ", "mean V "), withSky.value, 6e-5);
  EXPECT_NEAR(printed(sky.output, "patch ao r=0.5 ", "mean samples "), withSky.samples, 0.5);

  // --no-cache: computed again, no cache folder.
  const auto third = testing::runFxtruth(dir, "truth ao floor-wall --resolution 16 9 --radius 0.5 --max-samples 32 "
                                              "--target-stderr 0 --no-cache -o " + (dir / "fresh").string());
  ASSERT_EQ(third.exitCode, 0) << third.output;
  EXPECT_THAT(third.output, Not(HasSubstr("from the cache")));
  EXPECT_TRUE(fs::exists(dir / "fresh" / "floor-wall.ao.r0.5.exr"));
  EXPECT_FALSE(fs::exists(dir / "fresh" / "cache"));
}

TEST(TruthCli, TruthMbWritesBlurredAndSharpAndPrintsTheShutter) {
  testing::TempDir dir;
  const std::string args = "truth mb cornell-box --resolution 32 18 --exposure 0.25 --max-samples 64 "
                           "--target-stderr 0 -o " + (dir / "out").string();
  const auto first = testing::runFxtruth(dir, args);
  ASSERT_EQ(first.exitCode, 0) << first.output;
  // The scene's shutter center 0.5 with the exposure asked for.
  EXPECT_THAT(first.output, HasSubstr("cornell-box mb: shutter [0.375, 0.625] (exposure 0.25)"));
  const fs::path mb = dir / "out" / "cornell-box.mb.exr", sharp = dir / "out" / "cornell-box.sharp.exr";
  ASSERT_TRUE(fs::exists(mb));
  ASSERT_TRUE(fs::exists(sharp));
  const Image blurred = readExr(mb);
  auto se = blurred.channel("mb.stderr");
  auto ns = blurred.channel("mb.samples");
  double seSum = 0.0, seMax = 0.0, nSum = 0.0;
  int integrated = 0;
  for (std::size_t i = 0; i < se.size(); ++i) {
    seSum += se[i], seMax = std::max(seMax, double(se[i])), nSum += ns[i];
    integrated += ns[i] > 1.0f;
  }
  const double n = double(se.size());
  EXPECT_NEAR(printed(first.output, "cornell-box mb: shutter", "mean stderr "), seSum / n, 6e-6);
  EXPECT_NEAR(printed(first.output, "cornell-box mb: shutter", "max stderr "), seMax, 6e-6);
  EXPECT_NEAR(printed(first.output, "cornell-box mb: shutter", "mean samples "), nSum / n, 0.5);
  EXPECT_GT(integrated, 0) << "the sliding block's pixels are integrated";
  EXPECT_GT(seMax, 0.0);
  // The sharp frame: color, depth and velocity of the same shutter.
  const Image frame = readExr(sharp);
  EXPECT_EQ(frame.width(), 32);
  for (const char* c : {"color.R", "gbuffer.Z", "velocity.X", "velocity.Y"}) EXPECT_NO_THROW((void)frame.channel(c)) << c;
  EXPECT_THAT(first.output, HasSubstr(" rays in "));

  const auto second = testing::runFxtruth(dir, args);
  ASSERT_EQ(second.exitCode, 0) << second.output;
  EXPECT_THAT(second.output, HasSubstr("cornell-box mb: from the cache (no rays traced)"));

  // At 4 x 2 pixels one pixel more or less in a mean shows in its printed digits.
  const auto tiny = testing::runFxtruth(dir, "truth mb cornell-box --resolution 4 2 --exposure 1 --max-samples 64 "
                                                 "--target-stderr 0 --no-cache -o " + (dir / "tiny").string());
  ASSERT_EQ(tiny.exitCode, 0) << tiny.output;
  {
    const Image small = readExr(dir / "tiny" / "cornell-box.mb.exr");
    auto sn = small.channel("mb.samples");
    double sum = 0.0;
    for (float v : sn) sum += v;
    EXPECT_EQ(sn.size(), 8u);
    EXPECT_GT(sum, 8.0) << "some pixel is integrated, so the mean is not 1";
    EXPECT_NEAR(printed(tiny.output, "cornell-box mb: shutter", "mean samples "), sum / 8.0, 0.5);
  }

  // Exposure 0: nothing moves while the shutter is open: the sharp frame, stderr 0.
  const auto still = testing::runFxtruth(dir, "truth mb cornell-box --resolution 16 9 --exposure 0 -o " +
                                                  (dir / "still").string());
  ASSERT_EQ(still.exitCode, 0) << still.output;
  EXPECT_THAT(still.output, HasSubstr("has no motion over the shutter: ground truth = sharp frame"));
  EXPECT_NEAR(printed(still.output, "cornell-box mb: shutter", "max stderr "), 0.0, 0.0);
}

constexpr const char* kSpec = R"({
  "name": "tiny",
  "scenes": ["cornell-box", "floor-wall"],
  "resolution": [32, 18],
  "truth": {"ao": {"max_samples": 64, "target_stderr": 0, "heightfield": false},
            "motion_blur": {"max_samples": 64, "target_stderr": 0}},
  "ao": [{"tier": "current-gen", "radius": 0.5}],
  "motion_blur": [{"tier": "current-gen"}],
  "timing_repeats": 1
})";

// Lines of a dry-run plan: "<scene> <job ...> <status>", counted by job kind and status. Only
// the scene, the job's words and the status words are read, so columns added to the plan's
// lines (costs, estimates) do not break it.
struct Plan {
  int shadeToRun = 0, shadeStored = 0, truthToRun = 0, truthCached = 0, gbuffers = 0;
  std::set<std::string> scenes;
};

Plan readPlan(const std::string& output) {
  Plan p;
  std::istringstream in(output);
  std::string line;
  const std::regex job(R"(^\s+(\S+)\s+(gbuffer|truth \S+|shade\+compare \S+ \S+)\b.*\b(to run|stored|cached)\b)");
  while (std::getline(in, line)) {
    std::smatch m;
    if (!std::regex_search(line, m, job)) continue;
    p.scenes.insert(m[1]);
    const std::string kind = m[2], status = m[3];
    if (kind == "gbuffer") ++p.gbuffers;
    else if (kind.rfind("truth", 0) == 0) (status == "cached" ? p.truthCached : p.truthToRun)++;
    else (status == "stored" ? p.shadeStored : p.shadeToRun)++;
  }
  return p;
}

json runJson(const fs::path& out) {
  std::ifstream in(out / "run.json");
  return json::parse(in);
}

TEST(TruthCli, SweepDryRunListsEveryJobAndWhatTheStoreHolds) {
  testing::TempDir dir;
  const auto spec = dir.write("tiny.sweep.json", kSpec);
  const std::string out = (dir / "out").string();
  const auto plan = testing::runFxtruth(dir, "sweep " + spec.string() + " --dry-run -o " + out);
  ASSERT_EQ(plan.exitCode, 0) << plan.output;
  EXPECT_THAT(plan.output, HasSubstr("plan of 'tiny'"));
  const Plan before = readPlan(plan.output);
  EXPECT_EQ(before.scenes, (std::set<std::string>{"cornell-box", "floor-wall"}));
  // cornell-box: AO (its three radii, the spec's 0.5) and motion blur; floor-wall: AO only.
  EXPECT_EQ(before.shadeToRun, 3) << plan.output;
  EXPECT_EQ(before.shadeStored, 0);
  EXPECT_EQ(before.truthToRun, 3) << "AO of each scene and cornell-box's motion blur";
  EXPECT_EQ(before.truthCached, 0);
  EXPECT_EQ(before.gbuffers, 2);
  EXPECT_FALSE(fs::exists(dir / "out" / "run.json")) << "a dry run writes no results";
  EXPECT_FALSE(fs::exists(dir / "out" / "results.csv"));

  const auto run = testing::runFxtruth(dir, "sweep " + spec.string() + " -o " + out);
  ASSERT_EQ(run.exitCode, 0) << run.output;
  EXPECT_EQ(runJson(dir / "out")["rows"]["computed"], 3);

  const auto again = testing::runFxtruth(dir, "sweep " + spec.string() + " --dry-run -o " + out);
  ASSERT_EQ(again.exitCode, 0) << again.output;
  const Plan after = readPlan(again.output);
  EXPECT_EQ(after.shadeToRun, 0) << again.output;
  EXPECT_EQ(after.shadeStored, 3);
  EXPECT_EQ(after.truthCached, 3);
  EXPECT_EQ(after.truthToRun, 0);
}

TEST(SweepRerun, OneShaderByteOrAnotherVersionRecomputesTheRowsAndNoTruth) {
  testing::TempDir dir;
  const auto spec = dir.write("tiny.sweep.json", kSpec);
  const std::string out = (dir / "out").string();
  const std::string sweep = "sweep " + spec.string() + " -o " + out;
  auto counts = [&](const std::string& args, const std::string& env = "") {
    const auto r = testing::runFxtruth(dir, args, env);
    EXPECT_EQ(r.exitCode, 0) << r.output;
    const json j = runJson(dir / "out");
    return std::array<int, 4>{j["rows"]["computed"].get<int>(), j["rows"]["reused"].get<int>(),
                              j["truth"]["computed"].get<int>(), j["rows"]["total"].get<int>()};
  };
  using Counts = std::array<int, 4>;  // rows computed, rows reused, truth computed, rows
  EXPECT_EQ(counts(sweep), (Counts{3, 0, 3, 3}));
  EXPECT_EQ(counts(sweep), (Counts{0, 3, 0, 3})) << "nothing changed: every row reused";

  // A copy of the shaders with one byte changed (a comment: the output is the same, the key not).
  const fs::path edited = dir / "shaders";
  fs::copy(testing::sourceDir() / "shaders", edited, fs::copy_options::recursive);
  {
    std::ifstream in(edited / "motionblur" / "tile_max.comp");
    std::string text((std::istreambuf_iterator<char>(in)), {});
    in.close();
    ASSERT_EQ(text.substr(0, 3), "// ") << "the file opens with a comment";
    text.insert(text.begin() + 2, ' ');  // one byte more inside that comment
    std::ofstream(edited / "motionblur" / "tile_max.comp", std::ios::binary) << text;
  }
  const std::string withEdit = sweep + " --shaders " + edited.string();
  EXPECT_EQ(counts(withEdit), (Counts{3, 0, 0, 3})) << "every row reads the shader hash; the truth does not";
  EXPECT_EQ(counts(withEdit), (Counts{0, 3, 0, 3})) << "the edited shaders' rows are stored too";
  EXPECT_EQ(counts(sweep), (Counts{0, 3, 0, 3})) << "the original shaders' rows are still there";

  // Another recorded fxtruth version (the test hook of pipeline/versions.cpp).
  EXPECT_EQ(counts(sweep, "FXTRUTH_VERSION_TAG=other"), (Counts{3, 0, 0, 3}));
  EXPECT_EQ(runJson(dir / "out")["versions"]["fxtruth"].get<std::string>().find("+other") != std::string::npos, true);
  EXPECT_EQ(counts(sweep), (Counts{0, 3, 0, 3}));
}

}  // namespace
}  // namespace fxt::truth_cli_test
