// A gate's baseline: for every row (scene x effect x setting x truth budget) of the approved
// shaders, its metrics and its shader output image, with the versions, device and truth keys it
// was made with (docs/gate.md). A folder: baseline.json and images/*.exr, each image checked
// against the checksum baseline.json records.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <string>

#include "core/image.h"
#include "pipeline/plan_filter.h"
#include "pipeline/result_table.h"

namespace fxt {

// What a row is about, independent of the shaders and the truth's seed: scene id, effect,
// setting label, AO radius and truth budget. Baseline and candidate rows meet on it.
std::string rowIdentity(const ResultRow& row);

struct BaselineEntry {
  ResultRow row;               // the wide row as the approved shaders made it
  std::string image;           // relative to the baseline folder
  std::string imageChecksum;   // of its size, channel names and pixel bits
};

struct Baseline {
  nlohmann::json meta;                           // versions, device, spec, created
  std::map<std::string, BaselineEntry> entries;  // by rowIdentity
};

inline constexpr const char* kBaselineFormat = "fxtruth-baseline-1";

// Throws fxt::Error naming the file and what is wrong (missing, another format, a bad entry).
Baseline loadBaseline(const std::filesystem::path& folder);
// The entry's image, verified against its checksum (throws fxt::Error when it does not match).
Image loadBaselineImage(const std::filesystem::path& folder, const BaselineEntry& entry);

// Collects rows and images, then writes them: images first, baseline.json last (atomically),
// so a reader never sees an entry whose image is not there yet.
class BaselineWriter {
 public:
  explicit BaselineWriter(std::filesystem::path folder);
  // Adds or replaces the row's entry; writes its image now.
  void add(const ResultRow& row, const Image& image);
  // Keeps the entries of `previous` that were not replaced (update and approve).
  void keep(const Baseline& previous, const std::filesystem::path& previousFolder);
  void commit(const nlohmann::json& meta);
  [[nodiscard]] std::size_t size() const { return entries_.size(); }

 private:
  std::filesystem::path folder_;
  std::map<std::string, BaselineEntry> entries_;
};

// Whether a baseline row passes the filter (scene id and name, effect, setting).
bool filterMatchesRow(const PlanFilter& filter, const ResultRow& row);

}  // namespace fxt
