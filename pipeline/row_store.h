// Finished comparisons, kept in the store beside the ground truth: one JSON row per key, so a
// rerun (after an interrupt, or of the same sweep) reuses every comparison already made.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "pipeline/result_table.h"

namespace fxt {

class RowStore {
 public:
  explicit RowStore(std::filesystem::path folder);
  [[nodiscard]] bool contains(const std::string& key) const;
  // nullopt when missing or unreadable (an unreadable entry is removed).
  [[nodiscard]] std::optional<ResultRow> load(const std::string& key) const;
  void store(const std::string& key, const ResultRow& row) const;  // atomic

 private:
  [[nodiscard]] std::filesystem::path pathFor(const std::string& key) const;
  std::filesystem::path folder_;
};

}  // namespace fxt
