// One entry of a content-addressed store (the truth cache, the row store), read and verified:
// the value, or why it is damaged. Both stores load through loadCheckedEntry, so they treat a
// damaged entry alike: read again once, then reported and removed (a run recomputes it).
#pragma once

#include <spdlog/spdlog.h>

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>

namespace fxt {

template <typename T>
struct CheckedEntry {
  std::optional<T> value;  // set when the entry verifies
  std::string problem;     // why it does not, when it is there (empty: missing or good)
};

// `check()` reads and verifies the entry at `path`. On a shared store another host may have
// renamed a good entry over the one just read (NFS then fails the read with ESTALE), so a
// damaged entry is read once more before it is called damaged and removed. `what` names the
// store's entries in the warning ("cache entry", "stored row").
template <typename T, typename Check>
std::optional<T> loadCheckedEntry(const std::filesystem::path& path, std::string_view what, Check&& check) {
  CheckedEntry<T> entry = check();
  if (!entry.problem.empty()) entry = check();
  if (!entry.problem.empty()) {
    spdlog::warn("{} {} is damaged ({}): recomputing", what, path.string(), entry.problem);
    std::error_code ec;
    std::filesystem::remove(path, ec);
  }
  return std::move(entry.value);
}

}  // namespace fxt
