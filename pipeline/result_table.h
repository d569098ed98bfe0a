// Tidy results: one row per scene x effect x setting, columns in first-seen order, written as
// CSV (pandas/spreadsheets read it directly) and JSON (an array of objects).
#pragma once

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

  // Atomic writes (temporary file + rename). Missing cells are empty in CSV, absent in JSON;
  // non-finite numbers are written as empty / null, never as "nan".
  void writeCsv(const std::filesystem::path& path) const;
  void writeJson(const std::filesystem::path& path) const;

 private:
  std::vector<ResultRow> rows_;
};

// Rows of `rows` (indices) on the accuracy-vs-cost Pareto front: no other row has both
// error <= and cost <= with one of them strictly lower. Rows missing either number are skipped.
// Sorted by cost.
std::vector<std::size_t> paretoFront(const std::vector<ResultRow>& rows, const std::string& error,
                                     const std::string& cost);

std::string formatCell(const Cell& cell);  // numbers with up to 6 significant digits

}  // namespace fxt
