// `fxtruth report DIR`: a run's output folder (run, sweep or gate) as a static HTML report in
// DIR/report/, opened from file:// with no server: index.html (every row, sortable and
// filterable, the plots, the gate's verdict, versions, device, command line) and a page per
// row (truth, shader output, height-field reference, error and FLIP maps, a gate's baseline;
// wipe, flip, zoom, pan and a readout). Layout and data formats: docs/report.md.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>

namespace fxt::report {

struct ReportOptions {
  // A gate's baseline folder: each row page then shows the approved output and the
  // candidate-vs-baseline difference. Empty: none.
  std::filesystem::path baseline;
  // The store of the run; empty: the "cache" of its run.json.
  std::filesystem::path cache;
};

struct ReportSummary {
  std::filesystem::path folder;  // DIR/report
  std::size_t rows = 0;
  std::size_t truths = 0;
  std::uintmax_t bytes = 0;  // every file of the report
  double seconds = 0.0;
  std::size_t rowsWithoutPictures = 0;  // their truth or output was not found: a page says so
};

// Builds the report in a temporary folder beside DIR/report and swaps it in whole. Throws
// fxt::Error naming the file when the folder is not a finished run's; a row whose truth or
// shader output cannot be found (images/ and the store) gets a page that says so, and a warning.
ReportSummary writeReport(const std::filesystem::path& runFolder, const ReportOptions& options = {});

}  // namespace fxt::report
