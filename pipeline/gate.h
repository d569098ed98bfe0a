// The gate: candidate shaders judged against a baseline and tolerances, row by row
// (docs/gate.md). Two kinds of checks, both on by default: against the truth (a metric may not
// grow past its tolerance, and only growth the ground truth's own noise cannot explain counts;
// the baseline's output is re-scored against the same truth image as the candidate's, so a new
// truth seed or version moves both alike), and against the baseline's own output (how far the
// image moved: what catches a change that shifts the look while truth-RMSE improves).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/baseline.h"
#include "pipeline/sweep_runner.h"
#include "pipeline/tolerances.h"

namespace fxt {

struct GateCheck {
  std::string kind;    // "truth", "output" or "time"
  std::string mask;    // "all", "edges", ...
  std::string metric;  // "rmse", "changed_pixels", "ms", ...
  double baseline = 0.0;
  double candidate = 0.0;
  double growth = 0.0;  // candidate - baseline (abs_bias: |c| - |b|; output checks: the value)
  double noise = 0.0;   // growth the truth's noise can explain (z standard errors); 0 for output
  double warnLimit = 0.0;
  double failLimit = 0.0;
  Limit::Level level = Limit::Level::Pass;
};

enum class GateStatus { Pass, Warn, Fail, New };
const char* gateStatusName(GateStatus status);  // "pass", "warn", "fail", "new"

struct GateRowVerdict {
  std::string id;  // rowIdentity
  ResultRow row;   // the candidate's row
  GateStatus status = GateStatus::Pass;
  std::vector<GateCheck> checks;
  std::vector<std::string> notes;
  double severity = 0.0;             // worst growth / fail limit over the checks: sorts the summary
  std::string heatmap;               // PNG of |candidate - baseline| (failing rows), relative path
};

struct GateVerdict {
  GateStatus status = GateStatus::Pass;
  std::vector<GateRowVerdict> rows;
  std::vector<std::string> notes;          // device or version drift, truths changed, ...
  std::vector<std::string> notInPlan;      // baseline rows this run did not make
  int passed = 0, warned = 0, failed = 0, fresh = 0;
};

struct GateOptions {
  std::filesystem::path baseline;   // the baseline folder
  Tolerances tolerances = defaultTolerances();
  bool gateTime = false;            // also fail on device-time growth (median of repeats)
  std::filesystem::path output;     // heatmaps/ and candidate/ go here
};

// Judges every row a sweep makes (use as its RowObserver), then finish().
class GateJudge {
 public:
  GateJudge(const GateOptions& options, const Baseline& baseline);
  void operator()(const RowContext& row);
  // `versions`: the candidate run's, to report drift against the baseline's.
  GateVerdict finish(const Versions& versions, const PlanFilter& filter);

 private:
  const GateOptions& options_;
  const Baseline& baseline_;
  BaselineWriter candidate_;  // the candidate as a baseline folder, for `baseline approve`
  GateVerdict verdict_;
};

}  // namespace fxt
