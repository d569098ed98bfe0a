// The report library: escaping of data scripts, the pixel-plane codec, the plots' data, and a
// report written from a small synthetic run folder (names with markup stay out of the pages).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <unistd.h>

#include "core/error.h"
#include "core/image.h"
#include "core/image_io.h"
#include "report/plane_codec.h"
#include "report/plot_specs.h"
#include "report/report_writer.h"
#include "report/run_folder.h"
#include "report/script_data.h"

namespace fxt::report::report_test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class ReportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("fxtruth-report-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "-" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The JSON inside a data script, parsed back.
json scriptValue(const std::string& script) {
  const std::string prefix = "(window.FXT_DATA = window.FXT_DATA || []).push(";
  EXPECT_EQ(script.rfind(prefix, 0), 0u);
  const auto end = script.rfind(");");
  return json::parse(script.substr(prefix.size(), end - prefix.size()));
}

TEST(ScriptSafeJson, NothingCanEndTheScriptAndTheValueSurvives) {
  const json value = {{"name", "</script><script>alert(1)</script> <!-- \u2028\u2029 \"q\" 'x'"}, {"n", 1.5}};
  const std::string text = scriptSafeJson(value);
  EXPECT_EQ(text.find("</"), std::string::npos);
  EXPECT_EQ(text.find("<!"), std::string::npos);
  EXPECT_EQ(text.find("\xE2\x80\xA8"), std::string::npos);
  EXPECT_EQ(text.find("\xE2\x80\xA9"), std::string::npos);
  EXPECT_EQ(json::parse(text), value);
}

TEST(ScriptSafeJson, InvalidUtf8IsReplacedNotThrown) {
  const json value = {{"name", std::string("bad \xC3\x28 byte")}};
  EXPECT_NO_THROW((void)scriptSafeJson(value));
}

TEST(PlaneCodec, RoundTripsToFloat16WithNaNKept) {
  std::vector<float> values = {0.0f, 1.0f, 0.123456f, -0.5f, std::nanf(""), 1e-5f, 65504.0f, 0.999f};
  const json plane = encodePlane(values, 4, 2);
  EXPECT_EQ(plane["w"], 4);
  EXPECT_EQ(plane["h"], 2);
  const std::vector<float> back = decodePlane(plane);
  ASSERT_EQ(back.size(), values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (std::isnan(values[i])) {
      EXPECT_TRUE(std::isnan(back[i]));
    } else {
      EXPECT_EQ(back[i], roundToHalf(values[i]));
      EXPECT_NEAR(back[i], values[i], std::abs(values[i]) * 1e-3 + 1e-7);
    }
  }
}

TEST(PlaneCodec, SmoothPlanesCompress) {
  std::vector<float> values(320 * 180, 1.0f);
  for (std::size_t i = 0; i < values.size(); i += 7) values[i] = 0.5f;
  const json plane = encodePlane(values, 320, 180);
  EXPECT_LT(plane["data"].get<std::string>().size(), values.size() * 2 / 4);
}

TEST(StderrHistogram, CountsEveryFiniteValueOnce) {
  const std::vector<float> values = {0.0f, 0.004f, 0.011f, 0.5f, std::nanf(""), INFINITY, 0.0199f};
  const StderrHistogram h = stderrHistogram("t", values, 0.02, 4);
  ASSERT_EQ(h.counts.size(), 4u);
  EXPECT_DOUBLE_EQ(h.binWidth, 0.005);
  EXPECT_EQ(h.counts[0], 2.0);  // 0 and 0.004
  EXPECT_EQ(h.counts[2], 1.0);  // 0.011
  EXPECT_EQ(h.counts[3], 2.0);  // 0.0199 and 0.5 (clamped into the last bin)
}

json aoRow(const std::string& scene, const std::string& setting, double taps, double rmse, double ms) {
  return {{"scene_id", scene}, {"scene", scene}, {"effect", "ao"}, {"tier", "dx11"}, {"setting", setting},
          {"row_key", "abcdef0123456789"}, {"radius", 0.5}, {"taps", taps}, {"all.rmse", rmse}, {"ms", ms},
          {"gt.key", "0123456789abcdef"}, {"gt.budget", 0}, {"gt.kind", "ray-traced"}, {"gt.heightfield_key", "none"},
          {"width", 4}, {"height", 2}};
}

TEST(PlotSpecs, EveryPlotHasItsDataAndPointsKnowTheirRow) {
  const json rows = json::array({aoRow("a", "dx11 taps=4", 4, 0.1, 1.0), aoRow("a", "dx11 taps=8", 8, 0.05, 2.0),
                                 aoRow("a", "dx11 taps=16", 16, 0.07, 3.0)});
  const auto plots = plotSpecs(rows, {stderrHistogram("a ao", {0.001f, 0.002f}, 0.01, 10)});
  std::vector<std::string> ids;
  for (const auto& p : plots) ids.push_back(p.id);
  EXPECT_THAT(ids, ::testing::ElementsAre("plot-taps-ao", "plot-radius-ao", "plot-tier", "plot-mask", "plot-pareto",
                                          "plot-stderr"));
  const PlotSpec& pareto = plots[4];
  const json& front = pareto.spec["data"][1]["values"];
  // taps=16 is slower and worse than taps=8: off the front.
  ASSERT_EQ(front.size(), 2u);
  EXPECT_EQ(front[0]["i"], 0);
  EXPECT_EQ(front[1]["i"], 1);
  for (const auto& p : pareto.spec["data"][0]["values"]) EXPECT_TRUE(p.contains("setting"));
}

TEST(RowImageNames, FollowTheRunnersNames) {
  json row = aoRow("scene", "dx11 taps=4", 4, 0.1, 1.0);
  const RowImageNames ao = rowImageNames(row);
  EXPECT_EQ(ao.candidate, "scene.ao.r0.5.dx11_taps_4.abcdef01.exr");
  EXPECT_EQ(ao.errorMaps, "scene.ao.r0.5.dx11_taps_4.abcdef01.error.exr");
  EXPECT_EQ(ao.truth, "scene.truth.ao.r0.5.01234567.exr");
  EXPECT_EQ(ao.heightField, "scene.truth.ao.r0.5.01234567.heightfield.exr");
  row["effect"] = "motion_blur";
  const RowImageNames mb = rowImageNames(row);
  EXPECT_EQ(mb.candidate, "scene.motion_blur.dx11_taps_4.abcdef01.exr");
  EXPECT_EQ(mb.truth, "scene.truth.mb.0123456789abcd.exr");
  EXPECT_EQ(rowIdentity(row), "scene/motion_blur/dx11 taps=4/budget 0");
}

TEST_F(ReportTest, MissingResultsIsAnErrorNamingTheFile) {
  try {
    (void)writeReport(dir_);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("results.json"));
  }
  EXPECT_FALSE(fs::exists(dir_ / "report"));
}

TEST_F(ReportTest, WritesPagesWhoseDataHoldsThePixelsAndNoMarkupFromTheRun) {
  const std::string hostile = "<img src=x onerror=alert(1)>";
  json row = aoRow(hostile, "dx11 \"q\" 'x'", 4, 0.1, 1.0);
  row["scene_id"] = "scene";  // the runner's file-safe id; the name stays hostile
  row["scene"] = hostile;
  json results = {{"run", {{"spec_name", "s </script>"}, {"command_line", {"fxtruth", "run"}}, {"cache", (dir_ / "cache").string()}}},
                  {"rows", json::array({row})}};
  std::ofstream(dir_ / "results.json") << results.dump();
  const RowImageNames names = rowImageNames(row);
  Image truth(4, 2), candidate(4, 2), errors(4, 2);
  auto v = truth.addChannel("ao.V", 0.5f);
  v[1] = std::nanf("");  // sky
  truth.addChannel("ao.stderr", 0.01f);
  truth.addChannel("ao.samples", 64.0f);
  candidate.addChannel("ao.V", 0.625f);
  candidate.addChannel("ao.mask", 1.0f);
  errors.addChannel("error.signed", 0.125f);
  errors.addChannel("error.abs", 0.125f);
  errors.addChannel("error.flip", 0.25f);
  fs::create_directories(dir_ / "images");
  writeExr(truth, dir_ / "images" / names.truth);
  writeExr(candidate, dir_ / "images" / names.candidate);
  writeExr(errors, dir_ / "images" / names.errorMaps);

  const ReportSummary summary = writeReport(dir_);
  EXPECT_EQ(summary.rows, 1u);
  EXPECT_EQ(summary.truths, 1u);
  const fs::path report = dir_ / "report";
  for (const char* file : {"index.html", "row-0000.html", "data/overview.js", "data/row-0000.js", "data/truth-000.js",
                           "assets/vega.js", "assets/viewer.js", "assets/overview.js", "assets/common.js", "assets/report.css"}) {
    EXPECT_TRUE(fs::exists(report / file)) << file;
  }
  for (const char* page : {"index.html", "row-0000.html"}) {
    const std::string html = readText(report / page);
    EXPECT_EQ(html.find("onerror"), std::string::npos) << page;
    EXPECT_EQ(html.find("\"q\""), std::string::npos) << page;
    EXPECT_THAT(html, ::testing::HasSubstr("script-src 'self'")) << page;
  }
  const json data = scriptValue(readText(report / "data/row-0000.js"));
  EXPECT_EQ(data["row"]["scene"], hostile);
  EXPECT_EQ(data["row"]["setting"], "dx11 \"q\" 'x'");
  EXPECT_THAT(decodePlane(data["layers"]["shader"][0]), ::testing::Each(0.625f));
  EXPECT_THAT(decodePlane(data["layers"]["flip"]), ::testing::Each(0.25f));
  const json truthData = scriptValue(readText(report / "data/truth-000.js"));
  const auto t = decodePlane(truthData["layers"]["truth"][0]);
  EXPECT_TRUE(std::isnan(t[1]));
  EXPECT_EQ(t[0], 0.5f);
  const json overview = scriptValue(readText(report / "data/overview.js"));
  EXPECT_EQ(overview["run"]["spec_name"], "s </script>");
  EXPECT_EQ(overview["rows"][0]["page"], "row-0000.html");
  EXPECT_EQ(summary.bytes > 0, true);

  // Written again, the report is replaced whole; no temporary folder is left.
  (void)writeReport(dir_);
  for (const auto& e : fs::directory_iterator(dir_)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  }
}

TEST_F(ReportTest, WritersOfOneFolderAtOnceAllSucceedAndLeaveOneReport) {
  json row = aoRow("scene", "dx11", 4, 0.1, 1.0);
  std::ofstream(dir_ / "results.json") << json({{"run", {{"cache", (dir_ / "cache").string()}}}, {"rows", {row}}}).dump();
  const RowImageNames names = rowImageNames(row);
  Image truth(4, 2), candidate(4, 2);
  truth.addChannel("ao.V", 0.5f);
  truth.addChannel("ao.stderr", 0.01f);
  candidate.addChannel("ao.V", 0.625f);
  fs::create_directories(dir_ / "images");
  writeExr(truth, dir_ / "images" / names.truth);
  writeExr(candidate, dir_ / "images" / names.candidate);
  std::vector<std::thread> writers;
  std::atomic<int> failed{0};
  for (int i = 0; i < 4; ++i) {
    writers.emplace_back([&] {
      for (int k = 0; k < 3; ++k) {
        try {
          (void)writeReport(dir_);
        } catch (const std::exception& e) {
          ADD_FAILURE() << e.what();
          ++failed;
        }
      }
    });
  }
  for (auto& w : writers) w.join();
  EXPECT_EQ(failed.load(), 0);
  EXPECT_TRUE(fs::exists(dir_ / "report" / "data" / "row-0000.js"));
  for (const auto& e : fs::recursive_directory_iterator(dir_)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  }
}

TEST_F(ReportTest, AMissingShaderOutputIsSaidOnTheRowsPage) {
  json row = aoRow("scene", "dx11", 4, 0.1, 1.0);
  std::ofstream(dir_ / "results.json") << json({{"run", {{"cache", (dir_ / "cache").string()}}}, {"rows", {row}}}).dump();
  Image truth(4, 2);
  truth.addChannel("ao.V", 0.5f);
  truth.addChannel("ao.stderr", 0.01f);
  fs::create_directories(dir_ / "images");
  writeExr(truth, dir_ / "images" / rowImageNames(row).truth);
  const ReportSummary summary = writeReport(dir_);
  EXPECT_EQ(summary.rowsWithoutPictures, 1u);
  const json data = scriptValue(readText(dir_ / "report" / "data/row-0000.js"));
  EXPECT_THAT(data["missing"].get<std::string>(), ::testing::HasSubstr("scene/ao/dx11/r=0.5/budget 0"));
  EXPECT_THAT(data["missing"].get<std::string>(), ::testing::HasSubstr(rowImageNames(row).candidate));
}

}  // namespace
}  // namespace fxt::report::report_test
