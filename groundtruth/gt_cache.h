// The content-addressed store of ground-truth images: an entry's key hashes everything its
// values depend on, so a hit can be trusted and a miss recomputed. Writes are atomic (temp
// file + rename); a truncated or corrupted entry (unreadable, or its pixel checksum or key do
// not match) is reported and treated as a miss.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "core/image.h"

namespace fxt {

// Bumped whenever ground-truth code changes the numbers it produces.
inline constexpr const char* kGroundTruthVersion = "gt-4";

class GroundTruthCache {
 public:
  explicit GroundTruthCache(std::filesystem::path folder);

  [[nodiscard]] std::filesystem::path pathFor(const std::string& key) const;
  [[nodiscard]] bool contains(const std::string& key) const;
  // The entry, or nullopt when it is missing or damaged (damaged entries are removed).
  [[nodiscard]] std::optional<Image> load(const std::string& key) const;
  // Stamps the key and a pixel checksum into the metadata, then writes atomically.
  void store(const std::string& key, Image image) const;

  [[nodiscard]] const std::filesystem::path& folder() const { return folder_; }

  // The hash of the channel names and pixel bits.
  static std::string pixelChecksum(const Image& image);

 private:
  std::filesystem::path folder_;
};

}  // namespace fxt
