// The content-addressed store of ground-truth images: an entry's key hashes everything its
// values depend on, so a hit can be trusted and a miss recomputed. Each entry carries its key
// and a checksum of its pixels, and is verified whenever it is read or asked about; writes are
// atomic (core/atomic_file.h), so many processes may share one cache without locks. A
// truncated or corrupted entry (unreadable, or its key or checksum do not match) is reported,
// naming the file, and treated as a miss.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "core/checked_entry.h"
#include "core/image.h"

namespace fxt {

// Bumped whenever ground-truth code changes the numbers it produces.
inline constexpr const char* kGroundTruthVersion = "gt-6";

class GroundTruthCache {
 public:
  explicit GroundTruthCache(std::filesystem::path folder);

  // `key` is alphanumeric (a ContentHash), at least 2 characters.
  [[nodiscard]] std::filesystem::path pathFor(const std::string& key) const;
  // True when the entry is there and verifies (read in full: key and pixel checksum), as
  // load() would find it; a damaged entry is reported but left for load() to remove.
  [[nodiscard]] bool contains(const std::string& key) const;
  // The entry, or nullopt when it is missing or damaged (damaged entries are removed).
  [[nodiscard]] std::optional<Image> load(const std::string& key) const;
  // Stamps the format, the key and the checksum into the metadata, then writes atomically.
  void store(const std::string& key, Image image) const;

  [[nodiscard]] const std::filesystem::path& folder() const { return folder_; }

  // Header fields of an entry, and the entry format they belong to.
  static constexpr const char* kFormatField = "cache.format";
  static constexpr const char* kKeyField = "cache.key";
  static constexpr const char* kChecksumField = "cache.checksum";
  static constexpr const char* kEntryFormat = "gt-entry-2";

  // The hash of the size, the channel names, the pixel bits and every metadata field but the
  // checksum itself.
  static std::string entryChecksum(const Image& image);

 private:
  using Checked = CheckedEntry<Image>;
  [[nodiscard]] Checked check(const std::string& key) const;

  std::filesystem::path folder_;
};

}  // namespace fxt
