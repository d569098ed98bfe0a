// A finished run's output folder as the report reads it: results.json (the run and its rows),
// the gate's verdict.json when there is one, and where each row's images are (the names the
// runner gives them, sweep_plan.h's rowImageStem and friends, from the row's own columns).
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace fxt::report {

struct RunFolder {
  std::filesystem::path folder;
  nlohmann::json run;   // run.json's content (results.json's "run")
  nlohmann::json rows;  // one object per row; NaN and infinities are null
  std::optional<nlohmann::json> verdict;  // verdict.json of a gate
};

// Throws fxt::Error naming the file when results.json is missing or not a run's.
RunFolder loadRunFolder(const std::filesystem::path& folder);

// Image file names (in images/) of one row, as the runner writes them.
struct RowImageNames {
  std::string candidate;   // "<scene>.<effect>[.r<radius>].<setting>.<key8>.exr"
  std::string errorMaps;   // the same with ".error.exr"
  std::string truth;       // AO: "<scene>.truth.ao.r<radius>.<key8>.exr"; MB: "<scene>.truth.mb.<key14>.exr"
  std::string heightField; // AO only: the truth's name with ".heightfield.exr"
  std::string gbuffer;     // "<scene>.gbuffer.exr"
};
RowImageNames rowImageNames(const nlohmann::json& row);

// The gate's identity of a row (pipeline/baseline.h's rowIdentity), from its JSON.
std::string rowIdentity(const nlohmann::json& row);

// The truth a row is compared with, for people: "<scene id> <effect>[ r=<radius>] budget <n>".
std::string truthLabel(const nlohmann::json& row);

// A JSON cell as text ("" when absent or null); numbers in their shortest exact form.
std::string cellText(const nlohmann::json& row, const std::string& column);

}  // namespace fxt::report
