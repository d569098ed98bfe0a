// The docs' examples are tests: every `$ fxtruth ...` line in a code block of README.md or
// docs/*.md runs, from a fresh folder that sees the repo's sweeps/, and must exit 0. A doc that
// shows a command a user cannot run fails here.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/run_binary.h"

namespace fxt::doc_examples_test {
namespace {

namespace fs = std::filesystem;

struct Example {
  std::string file;
  int line = 0;
  std::string args;  // after "fxtruth "
};

std::vector<Example> examples() {
  std::vector<fs::path> docs{fs::path(FXTRUTH_SOURCE_DIR) / "README.md"};
  for (const auto& e : fs::directory_iterator(fs::path(FXTRUTH_SOURCE_DIR) / "docs")) {
    if (e.path().extension() == ".md") docs.push_back(e.path());
  }
  std::vector<Example> out;
  for (const auto& doc : docs) {
    std::ifstream in(doc);
    std::string line;
    bool inBlock = false;
    int n = 0;
    while (std::getline(in, line)) {
      ++n;
      if (line.rfind("```", 0) == 0) {
        inBlock = !inBlock;
        continue;
      }
      const std::string prompt = "$ fxtruth ";
      if (inBlock && line.rfind(prompt, 0) == 0) {
        out.push_back({fs::relative(doc, FXTRUTH_SOURCE_DIR).string(), n, line.substr(prompt.size())});
      }
    }
  }
  return out;
}

TEST(DocExamples, EveryCommandInTheDocsRuns) {
  const auto all = examples();
  ASSERT_GE(all.size(), 3u) << "the docs lost their examples";
  testing::TempDir dir;
  fs::create_directory_symlink(fs::path(FXTRUTH_SOURCE_DIR) / "sweeps", dir / "sweeps");
  for (const auto& e : all) {
    const auto r = testing::runFxtruth(dir, e.args, "", dir.path());
    EXPECT_EQ(r.exitCode, 0) << e.file << ":" << e.line << ": fxtruth " << e.args << "\n" << r.output;
  }
}

}  // namespace
}  // namespace fxt::doc_examples_test
