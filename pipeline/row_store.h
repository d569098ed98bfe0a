// Finished comparisons, kept in the store beside the ground truth: one JSON row per key, so a
// rerun (after an interrupt, or of the same sweep) reuses every comparison already made. Each
// file carries its format, its key and a checksum of the row, and is verified whenever it is
// read or asked about: an edited, truncated or misplaced row is reported (naming the file) and
// recomputed, never returned. Writes are atomic (core/atomic_file.h), so many processes may
// share one store without locks.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>

#include "core/checked_entry.h"
#include "pipeline/result_table.h"

namespace fxt {

// A row as JSON, [[column, value], ...] in column order, exactly: NaN as null, infinities as
// {"double": "inf" | "-inf"}. The row store and the gate's baselines share it. rowFromJson
// throws std::runtime_error saying what is wrong (callers add where).
nlohmann::json rowToJson(const ResultRow& row);
ResultRow rowFromJson(const nlohmann::json& cells);

class RowStore {
 public:
  // Bumped whenever the file layout or the checksum's serialization changes.
  static constexpr const char* kFormat = "fxtruth-row-2";

  explicit RowStore(std::filesystem::path folder);
  // True when the row is there and verifies, as load() would find it; a damaged row is
  // reported but left for load() to remove.
  [[nodiscard]] bool contains(const std::string& key) const;
  // nullopt when missing or damaged (a damaged entry is removed).
  [[nodiscard]] std::optional<ResultRow> load(const std::string& key) const;
  void store(const std::string& key, const ResultRow& row) const;  // atomic

  // `key` is alphanumeric (a ContentHash).
  [[nodiscard]] std::filesystem::path pathFor(const std::string& key) const;

  // The hash of the format, the key and every cell (name, type, value bits; NaN counts as
  // "no value", as the JSON stores it).
  static std::string checksum(const std::string& key, const ResultRow& row);

 private:
  using Checked = CheckedEntry<ResultRow>;
  [[nodiscard]] Checked check(const std::string& key) const;

  std::filesystem::path folder_;
};

}  // namespace fxt
