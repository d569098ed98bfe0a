// A seeded fuzzer over the built-in manifests: each mutant (fields deleted, types swapped,
// extreme numbers, numbers as strings, huge arrays, path and control-character strings, cut or
// corrupted text) goes through the manifest loader and a tiny G-buffer, and may only succeed or
// throw fxt::Error: never another exception (an InvariantError is a bug), an abort or a crash.
// A sample of them also runs through the fxtruth binary, which may only exit 0 or 2.
#include <sys/wait.h>

#include <gtest/gtest.h>
#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>

#include "core/error.h"
#include "core/progress.h"
#include "groundtruth/gbuffer.h"
#include "scenes/manifest_loader.h"
#include "scenes/scene_library.h"
#include "hardening/json_mutator.h"
#include "support/temp_dir.h"

namespace fxt::manifest_fuzz_test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::damageText;
using testing::Dice;
using testing::mutate;

constexpr std::uint64_t kSeed = 0x5eedf00d7413ull;
constexpr int kMutants = 320;
constexpr int kBinaryEvery = 16;  // every 16th mutant also runs through the binary

struct Mutant {
  std::string base;  // built-in scene it came from
  std::string text;
};

std::vector<Mutant> makeMutants() {
  std::vector<std::pair<std::string, std::string>> bases;
  for (const auto& s : builtinScenes()) {
    std::ifstream in(s.manifest);
    std::stringstream text;
    text << in.rdbuf();
    bases.emplace_back(s.name, text.str());
  }
  Dice dice(kSeed);
  std::vector<Mutant> mutants;
  for (int i = 0; i < kMutants; ++i) {
    const auto& [name, text] = bases[static_cast<std::size_t>(i) % bases.size()];
    json doc = json::parse(text);
    // Mostly one edit, so that many mutants still load and reach the G-buffer.
    const std::size_t edits = dice(4) == 0 ? 2 + dice(2) : 1;
    for (std::size_t e = 0; e < edits; ++e) mutate(doc, dice);
    std::string out = doc.dump(-1, ' ', false, json::error_handler_t::replace);
    if (dice(8) == 0) out = damageText(out, dice);
    mutants.push_back({name, out});
  }
  return mutants;
}

std::string excerpt(const std::string& text) {
  return text.size() > 600 ? text.substr(0, 600) + "..." : text;
}

TEST(ManifestFuzz, EveryMutantLoadsOrFailsAsBadInput) {
  // Parsed as if it sat beside the built-in manifests, so their relative glTF paths resolve.
  const fs::path anchor = builtinSceneDir() / "fuzz-mutant.scene.json";
  Progress::setQuiet(true);
  spdlog::set_level(spdlog::level::err);  // mutants warn a lot; only the outcome matters
  EmbreeDevice device;
  int loaded = 0;
  int rejected = 0;
  const auto mutants = makeMutants();
  for (std::size_t i = 0; i < mutants.size(); ++i) {
    const Mutant& m = mutants[i];
    try {
      Scene scene = parseManifest(m.text, anchor);
      scene.resolution = {8, 6};  // the loader read the field; the G-buffer stays tiny
      RayScene rays(scene, device);
      const Image g = renderGBuffer(rays);
      for (const char* c : {"velocity.X", "velocity.Y", "color.R"}) {
        for (float v : g.channel(c)) ASSERT_TRUE(std::isfinite(v)) << c << " of mutant " << i;
      }
      ++loaded;
    } catch (const Error& e) {
      if (std::getenv("FXTRUTH_FUZZ_VERBOSE")) std::printf("mutant %zu: %s\n", i, e.what());
      ++rejected;
    } catch (const std::exception& e) {
      FAIL() << "mutant " << i << " of " << m.base << " (seed " << kSeed << "): not an fxt::Error: "
             << e.what() << "\n" << excerpt(m.text);
    }
  }
  std::printf("manifest fuzz: %zu mutants, %d loaded and rendered, %d rejected as bad input\n",
              mutants.size(), loaded, rejected);
  // Both outcomes must occur, or the mutations are too timid (or too wild) to test anything.
  EXPECT_GT(loaded, kMutants / 20);
  EXPECT_GT(rejected, kMutants / 4);
}

int runBinary(const fs::path& cwd, const std::string& args, std::string& output) {
  const std::string cmd = "cd " + cwd.string() + " && XDG_CACHE_HOME=" + (cwd / "xdg").string() +
                          " timeout 120 " + FXTRUTH_BINARY + " -q " + args + " 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return -1;
  std::array<char, 4096> buf;
  while (std::fgets(buf.data(), buf.size(), pipe)) output += buf.data();
  const int status = ::pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(ManifestFuzz, SampleThroughTheBinaryExitsZeroOrTwo) {
  testing::TempDir dir;
  // The mutants sit beside a copy of the library's assets, as a user's manifests would.
  fs::copy(builtinSceneDir() / "assets", dir / "assets", fs::copy_options::recursive);
  const auto mutants = makeMutants();
  int zero = 0, two = 0;
  for (std::size_t i = 0; i < mutants.size(); i += kBinaryEvery) {
    const std::string leaf = "mutant" + std::to_string(i) + ".scene.json";
    dir.write(leaf, mutants[i].text);
    std::string output;
    const int code = runBinary(dir.path(), "gbuffer " + leaf + " --resolution 8 6 -o out", output);
    EXPECT_TRUE(code == 0 || code == 2)
        << "mutant " << i << " exited " << code << "\n" << output << "\n" << excerpt(mutants[i].text);
    EXPECT_EQ(output.find("internal error"), std::string::npos) << output;
    (code == 0 ? zero : two) += 1;
  }
  std::printf("manifest fuzz through the binary: %d exited 0, %d exited 2\n", zero, two);
  // Nothing the mutants named (../../x, /etc/passwd) was written outside -o.
  for (const auto& e : fs::recursive_directory_iterator(dir.path())) {
    const std::string rel = fs::relative(e.path(), dir.path()).string();
    const bool expected = rel.rfind("assets", 0) == 0 || rel.rfind("out", 0) == 0 ||
                          rel.rfind("xdg", 0) == 0 || rel.rfind("mutant", 0) == 0;
    EXPECT_TRUE(expected) << "written outside -o: " << rel;
  }
}

}  // namespace
}  // namespace fxt::manifest_fuzz_test
