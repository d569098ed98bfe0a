// The pictures of one row, found where a run leaves them: images/ first (what `run` wrote), then
// the store (cache/ for truths, cache/outputs for shader outputs: a rerun that reused rows
// wrote no images), and for a gate the baseline folder's approved output. Planes are in the
// page's terms: the truth and its per-pixel stderr, the shader's output, the height-field
// reference (AO), signed error (shader - truth, mean over channels; NaN where not valid), FLIP.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/baseline.h"

namespace fxt::report {

struct Plane {
  int width = 0;
  int height = 0;
  std::vector<float> values;
};

// One picture: 1 plane (AO visibility, error maps) or 3 (linear RGB).
using Picture = std::vector<Plane>;

struct TruthPictures {
  Picture truth;
  std::optional<Plane> stderr_;     // empty: an exact truth (a sharp frame)
  std::optional<Picture> heightField;
  std::string source;               // where it came from, for the page: "images/...", "cache"
};

struct RowPictures {
  Picture candidate;
  std::optional<Plane> signedError;
  std::optional<Plane> flip;
  std::optional<Picture> baseline;       // a gate's approved output for this row
  std::optional<Plane> baselineDiff;     // candidate - baseline, mean over channels
  std::vector<std::string> notes;        // what could not be found, said on the page
};

struct PictureSources {
  std::filesystem::path images;   // the run's images/
  std::filesystem::path cache;    // the run's cache (run.json "cache")
  std::filesystem::path baselineFolder;  // a gate's baseline folder
  const Baseline* baseline = nullptr;     // loaded from it (null: not a gate)
};

// Throws fxt::Error naming the files tried when the truth cannot be found.
TruthPictures loadTruthPictures(const nlohmann::json& row, const PictureSources& sources);
// Throws fxt::Error naming the files tried when the shader output cannot be found.
RowPictures loadRowPictures(const nlohmann::json& row, const TruthPictures& truth, const PictureSources& sources);

}  // namespace fxt::report
