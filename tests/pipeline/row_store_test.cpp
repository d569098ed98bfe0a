// The row store: every cell type survives a round trip, and an edited, truncated, foreign or
// old-format row is never returned (contains() says so too, and load() removes it).
#include "pipeline/row_store.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <cmath>
#include <functional>
#include <fstream>
#include <sstream>
#include <thread>

#include "core/error.h"
#include "support/temp_dir.h"

namespace fxt::row_store_test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

ResultRow sampleRow() {
  ResultRow row;
  row.set("scene", "cornell-box").set("effect", "ao").set("taps", std::int64_t{9});
  row.set("mirrored_taps", true).set("all.rmse", 0.0123456789012345).set("all.bias", -0.0).set("ms", 1e-300);
  row.set("pixel_clamp", std::numeric_limits<double>::quiet_NaN());  // no value: stored as null
  row.set("all.psnr", std::numeric_limits<double>::infinity());        // a perfect match
  row.set("edges.low", -std::numeric_limits<double>::infinity());
  row.set("all.rmse_label", std::string("inf"));                       // a string, not a number
  return row;
}

json readJson(const fs::path& path) {
  std::ifstream in(path);
  return json::parse(in);
}

void writeJson(const fs::path& path, const json& j) { std::ofstream(path) << j.dump(); }

TEST(RowStore, EveryCellTypeRoundTripsExactly) {
  testing::TempDir dir;
  RowStore store(dir / "rows");
  const std::string key = "0123456789abcdef0123456789abcdef";
  EXPECT_FALSE(store.contains(key));
  EXPECT_FALSE(store.load(key).has_value());
  store.store(key, sampleRow());
  ASSERT_TRUE(store.contains(key));
  const auto back = store.load(key);
  ASSERT_TRUE(back.has_value());
  ASSERT_EQ(back->cells().size(), sampleRow().cells().size());
  EXPECT_EQ(back->text("scene"), "cornell-box");
  EXPECT_EQ(std::get<std::int64_t>(*back->find("taps")), 9);
  EXPECT_EQ(std::get<bool>(*back->find("mirrored_taps")), true);
  EXPECT_EQ(std::get<double>(*back->find("all.rmse")), 0.0123456789012345);  // bit for bit
  EXPECT_TRUE(std::signbit(std::get<double>(*back->find("all.bias"))));
  EXPECT_EQ(std::get<double>(*back->find("ms")), 1e-300);
  EXPECT_TRUE(std::isnan(std::get<double>(*back->find("pixel_clamp"))));
  EXPECT_EQ(std::get<double>(*back->find("all.psnr")), std::numeric_limits<double>::infinity());
  EXPECT_EQ(std::get<double>(*back->find("edges.low")), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(std::get<std::string>(*back->find("all.rmse_label")), "inf");
  const json j = readJson(store.pathFor(key));
  EXPECT_EQ(j.at("format"), RowStore::kFormat);
  EXPECT_EQ(j.at("key"), key);
  EXPECT_EQ(j.at("checksum"), RowStore::checksum(key, sampleRow()));
}

TEST(RowStore, AnEditedRowIsReportedRemovedAndNeverReturned) {
  testing::TempDir dir;
  RowStore store(dir / "rows");
  const std::string key = "aa";
  store.store(key, sampleRow());
  json j = readJson(store.pathFor(key));
  for (auto& cell : j["row"]) {
    if (cell[0] == "all.rmse") cell[1] = cell[1].get<double>() / 2;  // "better" numbers, by hand
  }
  writeJson(store.pathFor(key), j);
  EXPECT_FALSE(store.contains(key));
  EXPECT_TRUE(fs::exists(store.pathFor(key))) << "contains() only reports";
  EXPECT_FALSE(store.load(key).has_value());
  EXPECT_FALSE(fs::exists(store.pathFor(key))) << "load() removes, so the next run recomputes";
}

TEST(RowStore, EveryOtherKindOfDamageIsAMiss) {
  testing::TempDir dir;
  RowStore store(dir / "rows");
  auto damaged = [&](const std::string& key, const std::function<void(const fs::path&)>& damage) {
    store.store(key, sampleRow());
    damage(store.pathFor(key));
    return !store.contains(key) && !store.load(key).has_value();
  };
  EXPECT_TRUE(damaged("b1", [](const fs::path& p) { fs::resize_file(p, fs::file_size(p) / 2); }));
  EXPECT_TRUE(damaged("b2", [](const fs::path& p) { fs::resize_file(p, 0); }));
  EXPECT_TRUE(damaged("b3", [](const fs::path& p) {  // a cell's type changed: 9 -> 9.0
    json j = readJson(p);
    for (auto& cell : j["row"]) {
      if (cell[0] == "taps") cell[1] = 9.0;
    }
    writeJson(p, j);
  }));
  EXPECT_TRUE(damaged("b4", [](const fs::path& p) {  // a cell dropped
    json j = readJson(p);
    j["row"].erase(j["row"].begin());
    writeJson(p, j);
  }));
  EXPECT_TRUE(damaged("b5", [](const fs::path& p) {  // the old layout: key and row, no checksum
    json j = readJson(p);
    writeJson(p, json{{"key", j["key"]}, {"row", j["row"]}});
  }));
  EXPECT_TRUE(damaged("b6", [](const fs::path& p) {  // checksum recomputed for another key
    json j = readJson(p);
    j["key"] = "c7";
    writeJson(p, j);
  }));
  // A whole, valid row of another key, copied under this key's name.
  store.store("c8", sampleRow());
  fs::copy_file(store.pathFor("c8"), store.pathFor("c9"));
  EXPECT_FALSE(store.contains("c9"));
  EXPECT_FALSE(store.load("c9").has_value());
  EXPECT_TRUE(store.load("c8").has_value());
  // Nothing but verified rows is left behind.
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir / "rows")) left.push_back(e.path().filename().string());
  EXPECT_EQ(left, std::vector<std::string>{"c8.json"});
}

TEST(RowStore, ConcurrentStoresOfOneKeyLeaveOneVerifiedRow) {
  testing::TempDir dir;
  RowStore store(dir / "rows");
  std::vector<std::thread> threads;
  std::atomic<int> failures{0};
  for (int t = 0; t < 6; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < 30; ++i) {
        try {
          ResultRow row = sampleRow();
          row.set("all.rmse", 0.01 * t);
          store.store("dd", row);
          if (!store.load("dd")) ++failures;  // another writer's row, but always a whole one
        } catch (const std::exception&) {
          ++failures;
        }
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(failures.load(), 0);
  EXPECT_TRUE(store.contains("dd"));
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir / "rows")) ++files;
  EXPECT_EQ(files, 1u) << "no temporary left";
}

TEST(RowStore, KeysThatCouldNameAnotherPathAreABug) {
  testing::TempDir dir;
  RowStore store(dir / "rows");
  EXPECT_THROW((void)store.pathFor("../escape"), InvariantError);
  EXPECT_THROW((void)store.pathFor(""), InvariantError);
}

}  // namespace
}  // namespace fxt::row_store_test
