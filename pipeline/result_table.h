// Tidy results: one row per scene x effect x setting, columns in first-seen order, written as
// CSV (pandas/spreadsheets read it directly) and JSON (an array of objects).
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace fxt {

using Cell = std::variant<std::string, double, std::int64_t, bool>;

class ResultRow {
 public:
  ResultRow& set(const std::string& column, Cell value);  // replaces an existing column
  [[nodiscard]] const Cell* find(const std::string& column) const;
  [[nodiscard]] std::optional<double> number(const std::string& column) const;
  [[nodiscard]] std::string text(const std::string& column) const;  // "" when absent
  [[nodiscard]] const std::vector<std::pair<std::string, Cell>>& cells() const { return cells_; }

 private:
  std::vector<std::pair<std::string, Cell>> cells_;
};

class ResultTable {
 public:
  void add(ResultRow row) { rows_.push_back(std::move(row)); }
  [[nodiscard]] const std::vector<ResultRow>& rows() const { return rows_; }
  [[nodiscard]] std::vector<std::string> columns() const;

  // Atomic writes (temporary file + rename). Missing cells and NaN are empty in CSV; infinities
  // are "inf" / "-inf" (what pandas reads as float infinities), never "nan". JSON: an object
  // {"run": run, "rows": [one object per row]}, NaN and infinities as null.
  void writeCsv(const std::filesystem::path& path) const;
  void writeJson(const std::filesystem::path& path, const nlohmann::json& run) const;

 private:
  std::vector<ResultRow> rows_;
};

// Rows of `rows` (indices) on the accuracy-vs-cost Pareto front: no other row has both
// error <= and cost <= with one of them strictly lower. Rows missing either number are skipped.
// Sorted by cost.
std::vector<std::size_t> paretoFront(const std::vector<ResultRow>& rows, const std::string& error,
                                     const std::string& cost);

// Numbers in their shortest exact (round-trip) form: a table read back gives the same bits.
std::string formatCell(const Cell& cell);

// Writes `text` to `path` through a temporary file and a rename: readers see the old file or
// the whole new one, never a part.
void writeTextAtomically(const std::filesystem::path& path, const std::string& text);

}  // namespace fxt
