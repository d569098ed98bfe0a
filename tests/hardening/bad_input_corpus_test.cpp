// The bad-input corpus (tests/bad_inputs/, index cases.json): each case runs the real fxtruth
// binary as a user would and must end as the index says: exit 2 with a message naming the
// field, or exit 0 with the documented behaviour (a sanitized file name inside -o, an asset the
// option allows, an object still in the G-buffer). Never a crash, a hang or an internal error,
// and never a file written outside -o.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

#include "core/file_name.h"
#include "core/image_io.h"
#include "scenes/gltf_test_writer.h"
#include "support/run_binary.h"
#include "support/temp_dir.h"

namespace fxt::bad_input_corpus_test {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path corpusDir() { return testing::sourceDir() / "tests" / "bad_inputs"; }

struct Case {
  nlohmann::json spec;
  [[nodiscard]] std::string name() const { return spec.at("case").get<std::string>(); }
  [[nodiscard]] std::string get(const char* key, const std::string& fallback = "") const {
    return spec.contains(key) ? spec.at(key).get<std::string>() : fallback;
  }
};

// gtest prints the case by name, not as bytes.
void PrintTo(const Case& c, std::ostream* os) { *os << c.name(); }

std::vector<Case> loadCases() {
  std::ifstream in(corpusDir() / "cases.json");
  if (!in) return {};
  std::vector<Case> cases;
  for (const auto& c : nlohmann::json::parse(in)) cases.push_back({c});
  return cases;
}

// A fresh folder named after the case (gtest's parameterized names hold '/'), removed after.
class CaseDir {
 public:
  explicit CaseDir(const std::string& name) {
    std::random_device rd;
    root_ = fs::temp_directory_path() / ("fxtruth-corpus-" + name + "-" + std::to_string(rd()));
    fs::create_directories(root_);
  }
  ~CaseDir() {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }
  CaseDir(const CaseDir&) = delete;
  CaseDir& operator=(const CaseDir&) = delete;
  [[nodiscard]] const fs::path& root() const { return root_; }

 private:
  fs::path root_;
};

std::set<std::string> filesUnder(const fs::path& root) {
  std::set<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    files.insert(fs::relative(e.path(), root).string());
  }
  return files;
}

using Outcome = testing::CommandResult;

Outcome run(const fs::path& cwd, const fs::path& cache, const std::string& args) {
  // `timeout`: a case that blocks (a FIFO opened for reading) fails with 124 instead of hanging.
  return testing::runCommand("cd " + cwd.string() + " && XDG_CACHE_HOME=" + cache.string() + " timeout 120 " +
                             FXTRUTH_BINARY + " -q " + args + " 2>&1");
}

const std::string kTriangle = testing::bytesOf(std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0});

std::string smallPng() {
  return testing::pngBytes(2, 2, {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255});
}

std::string validGlb() {
  testing::GltfWriter w;
  const int mesh = w.addTriangleMesh("tri", {0, 0, 0, 1, 0, 0, 0, 1, 0});
  w.setScene({w.addNode({{"mesh", mesh}})});
  return w.glb();
}

void makeFifo(const fs::path& path) { ASSERT_EQ(::mkfifo(path.c_str(), 0600), 0) << path; }

// The files every case may refer to, and what a case's "setup" asks for.
void prepare(const Case& c, const fs::path& base) {
  const fs::path scene = base / "scene";
  const fs::path outside = base / "outside";
  fs::create_directories(scene);
  fs::create_directories(outside);
  fs::create_directories(base / "out");
  testing::writeFile(scene / "tri.bin", kTriangle);
  testing::writeFile(scene / "tex.png", smallPng());
  testing::writeFile(outside / "tri.bin", kTriangle);
  testing::writeFile(outside / "tex.png", smallPng());
  fs::copy_file(corpusDir() / "tri.gltf", outside / "tri.gltf");
  testing::writeFile(base / "cwd.bin", kTriangle);  // only in the working directory

  const std::string file = c.get("file");
  std::vector<std::string> copies;
  if (fs::exists(corpusDir() / file)) copies.push_back(file);
  if (c.spec.contains("also")) {
    for (const auto& a : c.spec.at("also")) copies.push_back(a.get<std::string>());
  }
  for (const auto& leaf : copies) {
    fs::create_directories((scene / leaf).parent_path());
    fs::copy_file(corpusDir() / leaf, scene / leaf, fs::copy_options::overwrite_existing);
  }

  const std::string setup = c.get("setup");
  const std::string valid =
      R"({"effects": ["ao"], "resolution": [16, 9], "camera": {"position": [0, 1, 5],)"
      R"( "look_at": [0, 0.5, 0]}, "objects": [{"shape": "box"}], "description": )";
  if (setup.empty()) {
  } else if (setup == "fifo-manifest" || setup == "fifo-main") {
    makeFifo(scene / file);
  } else if (setup == "directory-manifest") {
    fs::create_directory(scene / file);
  } else if (setup == "deep-nesting") {
    constexpr int kDepth = 100000;
    testing::writeFile(scene / file, valid + std::string(kDepth, '[') + std::string(kDepth, ']') + "}");
  } else if (setup == "invalid-utf8") {
    testing::writeFile(scene / file, valid + "\"\xff\xfe\"}");
  } else if (setup == "symlink-gltf") {
    fs::create_symlink(outside / "tri.gltf", scene / "link.gltf");
  } else if (setup == "symlink-buffer") {
    fs::create_symlink(outside / "tri.bin", scene / "link.bin");
  } else if (setup == "fifo-gltf") {
    makeFifo(scene / "fifo.gltf");
  } else if (setup == "fifo-buffer") {
    makeFifo(scene / "fifo.bin");
  } else if (setup == "fifo-image") {
    makeFifo(scene / "fifo.png");
  } else if (setup == "glb-truncated") {
    const std::string glb = validGlb();
    testing::writeFile(scene / file, glb.substr(0, glb.size() / 2));
  } else if (setup == "glb-empty") {
    testing::writeFile(scene / file, "");
  } else {
    FAIL() << "unknown setup '" << setup << "'";
  }
}

std::string verbArguments(const std::string& verb) {
  if (verb == "gbuffer") return "--resolution 16 9";
  // The fewest samples the settings allow: the corpus tests the input, not the estimator.
  return "--no-cache --min-samples 4 --max-samples 4 --replicates 4 --resolution 16 9";
}

class BadInput : public ::testing::TestWithParam<Case> {};

TEST_P(BadInput, EndsAsDocumented) {
  const Case& c = GetParam();
  SCOPED_TRACE(c.spec.dump());
  CaseDir dir(c.name());
  // Two folders deep, so that a name like "../../x" escaping -o would still land in the dir.
  const fs::path base = dir.root() / "w" / "a" / "b";
  prepare(c, base);
  if (::testing::Test::HasFatalFailure()) return;
  const auto before = filesUnder(dir.root());

  const std::string verb = c.get("verb", "gbuffer");
  const Outcome r = run(base, dir.root() / "xdg-cache",
                        c.get("global") + " " + verb + " scene/" + c.get("file") + " " +
                            verbArguments(verb) + " -o out");
  const int expected = c.spec.at("exit").get<int>();
  ASSERT_EQ(r.exitCode, expected) << r.output;
  EXPECT_THAT(r.output, ::testing::Not(HasSubstr("internal error")));
  if (c.spec.contains("message")) {
    for (const auto& m : c.spec.at("message")) EXPECT_THAT(r.output, HasSubstr(m.get<std::string>()));
  }

  // Whatever was written lies inside -o (or the cache the runner points at).
  for (const auto& f : filesUnder(dir.root())) {
    if (before.count(f) || f.rfind("xdg-cache", 0) == 0) continue;
    EXPECT_EQ(f.rfind("w/a/b/out", 0), 0u) << "written outside -o: " << f;
  }
  std::vector<std::string> writes;
  if (c.spec.contains("writes")) {
    for (const auto& w : c.spec.at("writes")) writes.push_back(w.get<std::string>());
  }
  if (c.spec.contains("writes_stem_of")) {
    writes.push_back(safeFileStem(c.get("writes_stem_of")) + c.get("writes_suffix"));
  }
  for (const auto& w : writes) EXPECT_TRUE(fs::is_regular_file(base / "out" / w)) << w << "\n" << r.output;
  if (c.spec.contains("visible_object")) {
    const Image g = readExr(base / "out" / (c.get("file").substr(0, c.get("file").find('.')) + ".gbuffer.exr"));
    const float id = c.spec.at("visible_object").get<float>();
    std::size_t pixels = 0;
    for (float v : g.channel("id.object")) pixels += v == id ? 1 : 0;
    EXPECT_GT(pixels, 0u) << "object " << id << " vanished from the G-buffer";
  }
}

std::string caseName(const ::testing::TestParamInfo<Case>& info) {
  std::string n = info.param.name();
  for (char& ch : n) ch = std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadInput, ::testing::ValuesIn(loadCases()), caseName);

// The index itself: big enough, every case has its file (or a setup that makes it), each
// finding of issue #13 is covered, and the tally of expected exit codes is what the docs say.
TEST(BadInputCorpus, CoversEveryFinding) {
  const auto cases = loadCases();
  ASSERT_GE(cases.size(), 60u);
  std::set<std::string> findings, names;
  int exit0 = 0, exit2 = 0;
  for (const auto& c : cases) {
    EXPECT_TRUE(names.insert(c.name()).second) << "duplicate case " << c.name();
    findings.insert(c.get("finding"));
    const int e = c.spec.at("exit").get<int>();
    (e == 0 ? exit0 : exit2) += 1;
    EXPECT_TRUE(e == 0 || e == 2) << c.name();
    if (c.get("setup").empty()) {
      EXPECT_TRUE(fs::exists(corpusDir() / c.get("file"))) << c.name();
    }
    if (e == 2) {
      EXPECT_TRUE(c.spec.contains("message")) << c.name() << " must name what was wrong";
    }
  }
  for (const char* f : {"1", "2", "3", "7", "11", "13"}) EXPECT_TRUE(findings.count(f)) << f;
  EXPECT_GT(exit0, 0);
  EXPECT_GT(exit2, 0);
  std::printf("bad-input corpus: %zu cases, %d expect exit 2, %d expect exit 0\n", cases.size(),
              exit2, exit0);
}

}  // namespace
}  // namespace fxt::bad_input_corpus_test
