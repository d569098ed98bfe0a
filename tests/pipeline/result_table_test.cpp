#include "pipeline/result_table.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

#include "support/temp_dir.h"

namespace fxt::result_table_test {
namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ResultTable, CsvHasTheUnionOfColumnsQuotedAndNoNan) {
  testing::TempDir dir;
  ResultTable t;
  t.add(ResultRow().set("scene", std::string("a,b")).set("rmse", 0.5));
  t.add(ResultRow().set("scene", std::string("c")).set("flip", NAN).set("taps", std::int64_t{9}));
  t.writeCsv(dir / "r.csv");
  EXPECT_EQ(slurp(dir / "r.csv"), "scene,rmse,flip,taps\n\"a,b\",0.5,,\nc,,,9\n");
  t.writeJson(dir / "r.json", nlohmann::json{{"spec_name", "t"}});
  const auto doc = nlohmann::json::parse(slurp(dir / "r.json"));
  EXPECT_EQ(doc["run"]["spec_name"], "t");
  const auto& j = doc["rows"];
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[0]["scene"], "a,b");
  EXPECT_TRUE(j[1]["flip"].is_null());
  EXPECT_EQ(j[1]["taps"], 9);
  EXPECT_FALSE(j[0].contains("taps"));
}

TEST(ResultTable, NumbersAreWrittenExactlyAndInfinitiesAsInf) {
  // Six significant digits would merge 0.1234561 and 0.1234562; the shortest round-trip form
  // reads back as the same double.
  const double a = 0.1234561, b = 0.1234562;
  EXPECT_NE(formatCell(a), formatCell(b));
  EXPECT_EQ(std::stod(formatCell(a)), a);
  EXPECT_EQ(std::stod(formatCell(1.0 / 3.0)), 1.0 / 3.0);
  EXPECT_EQ(formatCell(INFINITY), "inf");
  EXPECT_EQ(formatCell(-INFINITY), "-inf");
  EXPECT_EQ(formatCell(NAN), "");
  EXPECT_EQ(formatCell(true), "true");
}

TEST(Pareto, KeepsOnlyRowsNoOtherRowBeatsOnBoth) {
  std::vector<ResultRow> rows;
  auto row = [&](double err, double ms) { rows.push_back(ResultRow().set("rmse", err).set("ms", ms)); };
  row(0.10, 1.0);  // 0: front (cheapest)
  row(0.12, 2.0);  // 1: dominated by 0
  row(0.05, 3.0);  // 2: front
  row(0.05, 4.0);  // 3: dominated by 2 (same error, dearer)
  row(0.01, 9.0);  // 4: front
  row(0.02, 9.0);  // 5: dominated by 4
  rows.push_back(ResultRow().set("rmse", 0.001));  // 6: no cost: skipped
  EXPECT_EQ(paretoFront(rows, "rmse", "ms"), (std::vector<std::size_t>{0, 2, 4}));
}

}  // namespace
}  // namespace fxt::result_table_test
