// The gate end to end, as a CI job runs it: a baseline of the unedited shaders, then a corpus of
// edited copies (tests/gate_edits/), each with its expected verdict and the metric or reason the
// gate must name; JUnit read by a real XML parser; noise cannot fail a gate.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>

#include "support/run_binary.h"

namespace fxt::gate_test {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using nlohmann::json;

const fs::path kEdits = fs::path(FXTRUTH_SOURCE_DIR) / "tests" / "gate_edits";

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A copy of shaders/ with `find` replaced once by `replace` in `file`.
fs::path editedShaders(const fs::path& root, const json& edit) {
  const fs::path copy = root / "shaders";
  fs::remove_all(copy);
  fs::copy(fs::path(FXTRUTH_SOURCE_DIR) / "shaders", copy, fs::copy_options::recursive);
  const fs::path file = copy / edit.at("file").get<std::string>();
  std::string text = slurp(file);
  const std::string find = edit.at("find"), replace = edit.at("replace");
  const auto at = text.find(find);
  EXPECT_NE(at, std::string::npos) << file << ": the edit's text is gone; update the corpus";
  EXPECT_EQ(text.find(find, at + 1), std::string::npos) << file << ": the edit's text occurs twice";
  if (at != std::string::npos) text.replace(at, find.size(), replace);
  std::ofstream(file, std::ios::trunc) << text;
  return copy;
}

// One baseline for the whole suite (ground truth and rows shared through one cache).
class GateTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir();
    const auto r = run("baseline create " + (kEdits / "gate-test.sweep.json").string() + " -b " + base().string());
    ASSERT_EQ(r.exitCode, 0) << r.output;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static fs::path base() { return dir_->path() / "baseline"; }
  static fs::path cache() { return dir_->path() / "cache"; }
  static testing::CommandResult run(const std::string& args) {
    return testing::runFxtruth(*dir_, args + " --cache " + cache().string() + " -o " + (dir_->path() / "out").string());
  }
  static testing::CommandResult gate(const std::string& global, const std::string& out, const std::string& extra = "") {
    return testing::runFxtruth(*dir_, global + " gate -b " + base().string() + " --cache " + cache().string() +
                                          " -o " + out + " " + extra);
  }
  static inline testing::TempDir* dir_ = nullptr;
};

TEST_F(GateTest, EveryEditInTheCorpusGetsItsVerdict) {
  int edits = 0;
  for (const auto& e : fs::directory_iterator(kEdits)) {
    if (e.path().string().find(".edit.json") == std::string::npos) continue;
    ++edits;
    const json edit = json::parse(slurp(e.path()));
    const std::string name = e.path().filename().string();
    const fs::path work = dir_->path() / name;
    fs::create_directories(work);
    const fs::path shaders = editedShaders(work, edit);
    const auto r = gate("--shaders " + shaders.string(), (work / "gate").string());
    const std::string expect = edit.at("expect");
    const int code = expect == "pass" ? 0 : expect == "fail" ? 1 : 2;
    EXPECT_EQ(r.exitCode, code) << name << "\n" << r.output;
    if (edit.contains("names")) {
      EXPECT_THAT(r.output, HasSubstr(edit.at("names").get<std::string>())) << name;
    }
    if (expect == "fail") {
      // CI reads the verdict: JUnit parsed by a real XML parser, the summary's table, the heatmap.
      const std::string parse = "python3 -c \"import sys, xml.etree.ElementTree as ET; r = ET.parse(sys.argv[1]).getroot(); "
                                "cases = r.findall('.//testcase'); fails = [c for c in cases if c.find('failure') is not None]; "
                                "print(len(cases), len(fails), fails[0].find('failure').get('message'))\" " +
                                (work / "gate" / "junit.xml").string();
      FILE* pipe = ::popen(parse.c_str(), "r");
      ASSERT_NE(pipe, nullptr);
      char buf[4096] = {};
      const std::string said = std::fgets(buf, sizeof buf, pipe) ? buf : "";
      EXPECT_EQ(::pclose(pipe), 0) << name << ": junit.xml does not parse";
      int cases = 0, fails = 0;
      std::istringstream(said) >> cases >> fails;
      EXPECT_GT(fails, 0) << name << ": " << said;
      EXPECT_GE(cases, fails);
      EXPECT_THAT(said, HasSubstr("baseline")) << said;
      EXPECT_THAT(said, HasSubstr("tolerance")) << said;
      const std::string md = slurp(work / "gate" / "summary.md");
      EXPECT_THAT(md, HasSubstr("## fxtruth gate: FAIL"));
      EXPECT_THAT(md, HasSubstr("| verdict | row | check |"));
      const json verdict = json::parse(slurp(work / "gate" / "verdict.json"));
      EXPECT_EQ(verdict.at("status"), "fail");
      bool heatmap = false;
      for (const auto& row : verdict.at("rows")) {
        if (row.at("status") == "fail" && !row.at("heatmap").get<std::string>().empty()) {
          heatmap = fs::exists(work / "gate" / row.at("heatmap").get<std::string>());
        }
      }
      EXPECT_TRUE(heatmap) << name << ": a failing row without its heatmap";
    }
  }
  EXPECT_GE(edits, 8);
}

TEST_F(GateTest, ADarkerAoFailsAlthoughItsTruthRmseDropped) {
  const fs::path work = dir_->path() / "darker";
  fs::create_directories(work);
  const fs::path shaders = editedShaders(work, json::parse(slurp(kEdits / "ao-darker.edit.json")));
  const auto r = gate("--shaders " + shaders.string(), (work / "gate").string(), "--filter effect=ao");
  ASSERT_EQ(r.exitCode, 1) << r.output;
  const json verdict = json::parse(slurp(work / "gate" / "verdict.json"));
  int rmseDropped = 0;
  for (const auto& row : verdict.at("rows")) {
    EXPECT_EQ(row.at("status"), "fail") << row.at("id");
    for (const auto& c : row.at("checks")) {
      if (c.at("kind") == "truth" && c.at("metric") == "rmse" && c.at("delta").get<double>() < 0) {
        ++rmseDropped;
        EXPECT_EQ(c.at("level"), "pass");  // against the truth alone it looks like an improvement
      }
    }
  }
  EXPECT_GT(rmseDropped, 0) << "the test needs a row where darker AO lowered RMSE";
}

TEST_F(GateTest, NoiseCannotFailAGateButARegressionStillDoes) {
  // The same spec with another ground-truth seed: another truth, the same shaders.
  json spec = json::parse(slurp(kEdits / "gate-test.sweep.json"));
  spec["truth"]["ao"]["seed"] = 7;
  spec["truth"]["motion_blur"]["seed"] = 7;
  const fs::path work = dir_->path() / "seed";
  fs::create_directories(work);
  std::ofstream(work / "seed7.sweep.json") << spec.dump();
  auto r = gate("", (work / "same").string(), (work / "seed7.sweep.json").string());
  EXPECT_EQ(r.exitCode, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("re-scored"));
  const fs::path shaders = editedShaders(work, json::parse(slurp(kEdits / "ao-darker.edit.json")));
  r = gate("--shaders " + shaders.string(), (work / "darker").string(), (work / "seed7.sweep.json").string());
  EXPECT_EQ(r.exitCode, 1) << r.output;
}

TEST_F(GateTest, BadInputIsExit2AndAnEmptyPlanIsNotAPass) {
  auto r = gate("", (dir_->path() / "g1").string(), "--filter scene=no-such-scene");
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("no rows"));
  r = testing::runFxtruth(*dir_, "gate -b " + (dir_->path() / "nowhere").string());
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("no baseline here"));
  std::ofstream(dir_->path() / "bad.tolerances.json") << R"({"rules": [{"truth": {"rmsee": {"fail_abs": 1}}}]})";
  r = gate("", (dir_->path() / "g2").string(), "--tolerances " + (dir_->path() / "bad.tolerances.json").string());
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("rmsee"));
  r = testing::runFxtruth(*dir_, "gate --no-such-flag");
  EXPECT_EQ(r.exitCode, 2) << r.output;
}

TEST_F(GateTest, ApproveTakesTheCandidateIntoTheBaseline) {
  const fs::path work = dir_->path() / "approve";
  fs::create_directories(work);
  fs::copy(base(), work / "baseline", fs::copy_options::recursive);
  const fs::path shaders = editedShaders(work, json::parse(slurp(kEdits / "mb-weights.edit.json")));
  const std::string global = "--shaders " + shaders.string();
  const std::string args = " -b " + (work / "baseline").string() + " --cache " + cache().string();
  auto r = testing::runFxtruth(*dir_, global + " gate" + args + " -o " + (work / "g1").string());
  ASSERT_EQ(r.exitCode, 1) << r.output;
  r = testing::runFxtruth(*dir_, "baseline approve " + (work / "g1").string() + " -b " + (work / "baseline").string() +
                                     " --filter effect=motion_blur");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  r = testing::runFxtruth(*dir_, global + " gate" + args + " -o " + (work / "g2").string());
  EXPECT_EQ(r.exitCode, 0) << r.output;
}

}  // namespace
}  // namespace fxt::gate_test
