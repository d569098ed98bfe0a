// The long and wide tables say the same thing; fronts never mix truths.
#include "pipeline/sweep_outputs.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

namespace fxt::sweep_outputs_test {
namespace {

ResultRow row(const std::string& key, const std::string& truth, double rmse, double ms) {
  ResultRow r;
  r.set("row_key", key).set("scene", std::string("s")).set("scene_id", std::string("s"));
  r.set("effect", std::string("ao")).set("tier", std::string("dx11")).set("setting", std::string("dx11 " + key));
  r.set("radius", 0.5).set("taps", std::int64_t{9}).set("mirrored_taps", false);
  r.set("all.pixels", std::int64_t{100}).set("all.rmse", rmse).set("all.psnr", INFINITY);
  r.set("all.mse_noise_aware", rmse * rmse).set("all.mse_noise_aware_lo", 0.5 * rmse * rmse);
  r.set("all.mse_noise_aware_hi", 2 * rmse * rmse).set("all.resolved", true);
  r.set("edges.rmse", 2 * rmse).set("moving.pixels", std::int64_t{0});
  r.set("ms", ms).set("ms.min", 0.9 * ms).set("ms.max", 1.2 * ms).set("ms.gather", 0.5 * ms);
  r.set("screen_limit.rmse", 0.01).set("taps_x_pixels", 900.0);
  r.set("gt.key", truth).set("gt.stderr_mean", 0.004);
  return r;
}

TEST(LongTable, EveryMetricCellOfTheWideTableIsOneLongRowWithItsUnit) {
  ResultTable wide;
  wide.add(row("k1", "t1", 0.1, 2.0));
  wide.add(row("k2", "t1", 0.2, 1.0));
  const ResultTable tidy = longTable(wide);
  std::map<std::tuple<std::string, std::string, std::string>, const ResultRow*> byKey;
  for (const auto& l : tidy.rows()) {
    const auto k = std::make_tuple(l.text("row_key"), l.text("mask"), l.text("metric"));
    EXPECT_EQ(byKey.count(k), 0u) << "duplicate " << std::get<1>(k) << "." << std::get<2>(k);
    byKey[k] = &l;
    EXPECT_FALSE(l.text("unit").empty());
  }
  for (const auto& w : wide.rows()) {
    const std::string key = w.text("row_key");
    for (const auto& [name, cell] : w.cells()) {
      const auto dot = name.find('.');
      const std::string mask = name.substr(0, dot);
      if (mask != "all" && mask != "edges" && mask != "moving" && mask != "static") continue;
      const std::string metric = name.substr(dot + 1);
      if (metric.ends_with("_lo") || metric.ends_with("_hi")) continue;
      const auto it = byKey.find({key, mask, metric});
      ASSERT_NE(it, byKey.end()) << name;
      const double value = *it->second->number("value");
      if (const auto n = w.number(name)) {
        EXPECT_TRUE(value == *n || (std::isinf(value) && std::isinf(*n))) << name;
      } else {
        EXPECT_EQ(value, std::get<bool>(cell) ? 1.0 : 0.0) << name;
      }
    }
    const ResultRow& mse = *byKey.at({key, "all", "mse_noise_aware"});
    EXPECT_EQ(mse.number("lo"), w.number("all.mse_noise_aware_lo"));
    EXPECT_EQ(mse.number("hi"), w.number("all.mse_noise_aware_hi"));
    EXPECT_EQ(mse.text("unit"), "visibility^2");
    const ResultRow& ms = *byKey.at({key, "all", "ms"});
    EXPECT_EQ(ms.number("lo"), w.number("ms.min"));
    EXPECT_EQ(ms.number("hi"), w.number("ms.max"));
    EXPECT_EQ(byKey.at({key, "all", "ms.gather"})->text("unit"), "ms");
    EXPECT_EQ(byKey.at({key, "all", "screen_limit.rmse"})->text("unit"), "visibility");
    EXPECT_EQ(byKey.at({key, "all", "rmse"})->text("unit"), "visibility");
    EXPECT_EQ(byKey.count({key, "all", "gt.stderr_mean"}), 0u);  // truth stats are not metrics
  }
}

TEST(Pareto, FrontsAreKeptPerTruth) {
  ResultTable wide;
  wide.add(row("a", "truth-r0.25", 0.1, 1.0));
  wide.add(row("b", "truth-r0.25", 0.2, 2.0));  // dominated within its truth
  wide.add(row("c", "truth-r1", 0.3, 3.0));     // worse than a, but another truth: on its front
  const ResultTable front = paretoTable(wide);
  std::vector<std::string> keys;
  for (const auto& r : front.rows()) keys.push_back(r.text("row_key"));
  EXPECT_EQ(keys, (std::vector<std::string>{"a", "c"}));
}

}  // namespace
}  // namespace fxt::sweep_outputs_test
