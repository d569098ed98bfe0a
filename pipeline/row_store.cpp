#include "pipeline/row_store.h"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <limits>
#include <new>
#include <sstream>

#include "core/atomic_file.h"
#include "core/content_hash.h"
#include "core/error.h"

namespace fxt {

namespace fs = std::filesystem;
using nlohmann::json;

ResultRow rowFromJson(const json& cells) {
  if (!cells.is_array()) throw std::runtime_error("\"row\" is not a list of cells");
  ResultRow row;
  for (const auto& cell : cells) {
    if (!cell.is_array() || cell.size() != 2 || !cell[0].is_string()) {
      throw std::runtime_error("a cell is not a [name, value] pair");
    }
    const std::string name = cell[0].get<std::string>();
    const json& v = cell[1];
    if (v.is_string()) {
      row.set(name, v.get<std::string>());
    } else if (v.is_boolean()) {
      row.set(name, v.get<bool>());
    } else if (v.is_number_integer()) {
      row.set(name, v.get<std::int64_t>());
    } else if (v.is_number()) {
      row.set(name, v.get<double>());
    } else if (v.is_null()) {
      row.set(name, std::numeric_limits<double>::quiet_NaN());  // stored as null: no value
    } else if (v.is_object() && v.size() == 1 && v.contains("double") && (v["double"] == "inf" || v["double"] == "-inf")) {
      // JSON has no infinities; a PSNR of a perfect match is one and must read back as one.
      row.set(name, (v["double"] == "inf" ? 1.0 : -1.0) * std::numeric_limits<double>::infinity());
    } else {
      throw std::runtime_error("cell '" + name + "' holds neither a value nor null");
    }
  }
  return row;
}

json rowToJson(const ResultRow& row) {
  json cells = json::array();
  for (const auto& [name, cell] : row.cells()) {
    json v;
    std::visit(
        [&](const auto& x) {
          using T = std::decay_t<decltype(x)>;
          if constexpr (std::is_same_v<T, double>) {
            if (std::isinf(x)) {
              v = json{{"double", x > 0 ? "inf" : "-inf"}};
            } else {
              v = std::isfinite(x) ? json(x) : json(nullptr);
            }
          } else {
            v = x;
          }
        },
        cell);
    cells.push_back(json::array({name, v}));
  }
  return cells;
}

RowStore::RowStore(fs::path folder) : folder_(std::move(folder)) {
  std::error_code ec;
  fs::create_directories(folder_, ec);
  if (ec) throw makeError("{}: cannot create the row store: {}", folder_.string(), ec.message());
}

fs::path RowStore::pathFor(const std::string& key) const {
  // Keys come from ContentHash; anything else could name a path outside the store.
  FXT_CHECK_MSG(!key.empty() && std::all_of(key.begin(), key.end(),
                                            [](char c) { return std::isalnum(static_cast<unsigned char>(c)); }),
                "'{}' is not a row key", key);
  return folder_ / (key + ".json");
}

std::string RowStore::checksum(const std::string& key, const ResultRow& row) {
  ContentHash h;
  h.text(kFormat).text(key).value(row.cells().size());
  for (const auto& [name, cell] : row.cells()) {
    h.text(name);
    std::visit(
        [&](const auto& x) {
          using T = std::decay_t<decltype(x)>;
          if constexpr (std::is_same_v<T, std::string>) {
            h.text("s").text(x);
          } else if constexpr (std::is_same_v<T, bool>) {
            h.text(x ? "true" : "false");
          } else if constexpr (std::is_same_v<T, double>) {
            if (std::isfinite(x)) {
              h.text("d").value(x);
            } else if (std::isinf(x)) {
              h.text(x > 0 ? "+inf" : "-inf");
            } else {
              h.text("none");
            }
          } else {
            h.text("i").value(static_cast<std::int64_t>(x));
          }
        },
        cell);
  }
  return h.hex();
}

RowStore::Checked RowStore::check(const std::string& key) const {
  const fs::path path = pathFor(key);
  Checked result;
  std::ifstream in(path, std::ios::binary);
  if (!in) return result;  // missing
  std::stringstream text;
  text << in.rdbuf();
  try {
    const json j = json::parse(text.str());
    if (!j.is_object()) throw std::runtime_error("not a JSON object");
    if (j.value("format", "") != kFormat) throw std::runtime_error(fmt::format("its format is not {}", kFormat));
    if (j.value("key", "") != key) throw std::runtime_error("its key does not match");
    if (!j.contains("row") || !j.contains("checksum") || !j["checksum"].is_string()) {
      throw std::runtime_error("it has no row or no checksum");
    }
    ResultRow row = rowFromJson(j["row"]);
    if (j["checksum"].get<std::string>() != checksum(key, row)) {
      throw std::runtime_error("its cells do not match their checksum");
    }
    result.value = std::move(row);
  } catch (const std::bad_alloc&) {
    throw;  // out of memory says nothing about the entry
  } catch (const std::exception& e) {
    result.problem = e.what();
  }
  return result;
}

bool RowStore::contains(const std::string& key) const {
  const Checked entry = check(key);
  if (!entry.problem.empty()) {
    spdlog::warn("stored row {} is damaged ({}): a run will recompute it", pathFor(key).string(), entry.problem);
  }
  return entry.value.has_value();
}

std::optional<ResultRow> RowStore::load(const std::string& key) const {
  return loadCheckedEntry<ResultRow>(pathFor(key), "stored row", [&] { return check(key); });
}

void RowStore::store(const std::string& key, const ResultRow& row) const {
  const json entry{{"format", kFormat}, {"key", key}, {"checksum", checksum(key, row)}, {"row", rowToJson(row)}};
  writeFileAtomically(pathFor(key), entry.dump() + "\n");
}

}  // namespace fxt
