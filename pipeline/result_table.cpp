#include "pipeline/result_table.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>

#include "core/atomic_file.h"
#include "core/error.h"

namespace fxt {

namespace fs = std::filesystem;

ResultRow& ResultRow::set(const std::string& column, Cell value) {
  for (auto& [name, cell] : cells_) {
    if (name == column) {
      cell = std::move(value);
      return *this;
    }
  }
  cells_.emplace_back(column, std::move(value));
  return *this;
}

const Cell* ResultRow::find(const std::string& column) const {
  for (const auto& [name, cell] : cells_) {
    if (name == column) return &cell;
  }
  return nullptr;
}

std::optional<double> ResultRow::number(const std::string& column) const {
  const Cell* c = find(column);
  if (!c) return std::nullopt;
  if (const auto* d = std::get_if<double>(c)) return *d;
  if (const auto* i = std::get_if<std::int64_t>(c)) return static_cast<double>(*i);
  return std::nullopt;
}

std::string ResultRow::text(const std::string& column) const {
  const Cell* c = find(column);
  return c ? formatCell(*c) : std::string();
}

std::vector<std::string> ResultTable::columns() const {
  std::vector<std::string> names;
  std::set<std::string> seen;
  for (const auto& row : rows_) {
    for (const auto& [name, _] : row.cells()) {
      if (seen.insert(name).second) names.push_back(name);
    }
  }
  return names;
}

std::string formatCell(const Cell& cell) {
  return std::visit(
      [](const auto& v) -> std::string {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::string>) {
          return v;
        } else if constexpr (std::is_same_v<T, bool>) {
          return v ? "true" : "false";
        } else if constexpr (std::is_same_v<T, double>) {
          if (std::isnan(v)) return std::string();
          if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
          return fmt::format("{}", v);
        } else {
          return std::to_string(v);
        }
      },
      cell);
}

namespace {

std::string csvQuote(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

void writeAtomically(const fs::path& path, const std::string& text) {
  writeFileAtomically(path, text);
}

}  // namespace

void ResultTable::writeCsv(const fs::path& path) const {
  const auto names = columns();
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i) text += (i ? "," : "") + csvQuote(names[i]);
  text += "\n";
  for (const auto& row : rows_) {
    for (std::size_t i = 0; i < names.size(); ++i) {
      const Cell* c = row.find(names[i]);
      text += (i ? "," : "") + (c ? csvQuote(formatCell(*c)) : std::string());
    }
    text += "\n";
  }
  writeAtomically(path, text);
}

void writeTextAtomically(const fs::path& path, const std::string& text) { writeAtomically(path, text); }

void ResultTable::writeJson(const fs::path& path, const nlohmann::json& run) const {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& row : rows_) {
    nlohmann::json o = nlohmann::json::object();
    for (const auto& [name, cell] : row.cells()) {
      std::visit(
          [&](const auto& v) {
            using T = std::decay_t<decltype(v)>;
            if constexpr (std::is_same_v<T, double>) {
              o[name] = std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
            } else {
              o[name] = v;
            }
          },
          cell);
    }
    out.push_back(std::move(o));
  }
  writeAtomically(path, nlohmann::json{{"run", run}, {"rows", std::move(out)}}.dump(1) + "\n");
}

std::vector<std::size_t> paretoFront(const std::vector<ResultRow>& rows, const std::string& error,
                                     const std::string& cost) {
  std::vector<std::size_t> candidates;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto e = rows[i].number(error);
    const auto c = rows[i].number(cost);
    if (e && c && std::isfinite(*e) && std::isfinite(*c)) candidates.push_back(i);
  }
  // By cost, then error: a row is on the front when its error beats every cheaper row's.
  std::sort(candidates.begin(), candidates.end(), [&](std::size_t a, std::size_t b) {
    const double ca = *rows[a].number(cost), cb = *rows[b].number(cost);
    if (ca != cb) return ca < cb;
    const double ea = *rows[a].number(error), eb = *rows[b].number(error);
    return ea != eb ? ea < eb : a < b;
  });
  std::vector<std::size_t> front;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i : candidates) {
    const double e = *rows[i].number(error);
    if (e < best) {
      front.push_back(i);
      best = e;
    }
  }
  return front;
}

}  // namespace fxt
