#include "pipeline/row_store.h"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <fstream>
#include <sstream>

#include "core/error.h"

namespace fxt {

namespace fs = std::filesystem;
using nlohmann::json;

RowStore::RowStore(fs::path folder) : folder_(std::move(folder)) {
  std::error_code ec;
  fs::create_directories(folder_, ec);
  if (ec) throw makeError("{}: cannot create the row store: {}", folder_.string(), ec.message());
}

fs::path RowStore::pathFor(const std::string& key) const { return folder_ / (key + ".json"); }

bool RowStore::contains(const std::string& key) const { return fs::exists(pathFor(key)); }

std::optional<ResultRow> RowStore::load(const std::string& key) const {
  const fs::path path = pathFor(key);
  std::ifstream in(path);
  if (!in) return std::nullopt;
  std::stringstream text;
  text << in.rdbuf();
  try {
    const json j = json::parse(text.str());
    if (!j.is_object() || j.value("key", "") != key || !j.contains("row")) throw std::runtime_error("not a row of this key");
    ResultRow row;
    for (const auto& cell : j["row"]) {
      const std::string name = cell.at(0).get<std::string>();
      const json& v = cell.at(1);
      if (v.is_string()) {
        row.set(name, v.get<std::string>());
      } else if (v.is_boolean()) {
        row.set(name, v.get<bool>());
      } else if (v.is_number_integer()) {
        row.set(name, v.get<std::int64_t>());
      } else if (v.is_number()) {
        row.set(name, v.get<double>());
      } else {
        row.set(name, std::numeric_limits<double>::quiet_NaN());  // stored as null: no value
      }
    }
    return row;
  } catch (const std::exception& e) {
    spdlog::warn("{}: unreadable stored row ({}): recomputing", path.string(), e.what());
    std::error_code ec;
    fs::remove(path, ec);
    return std::nullopt;
  }
}

void RowStore::store(const std::string& key, const ResultRow& row) const {
  json cells = json::array();
  for (const auto& [name, cell] : row.cells()) {
    json v;
    std::visit(
        [&](const auto& x) {
          using T = std::decay_t<decltype(x)>;
          if constexpr (std::is_same_v<T, double>) {
            v = std::isfinite(x) ? json(x) : json(nullptr);
          } else {
            v = x;
          }
        },
        cell);
    cells.push_back(json::array({name, v}));
  }
  const fs::path path = pathFor(key);
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << json{{"key", key}, {"row", cells}}.dump() << "\n";
    if (!out) throw makeError("{}: cannot write", tmp.string());
  }
  fs::rename(tmp, path);
}

}  // namespace fxt
