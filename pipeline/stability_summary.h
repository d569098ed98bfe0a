// The breaking-point summary of a sweep over stress scenes (docs/stability.md): per effect,
// setting (tier and production format) and stress family, along each parameter the spec gave
// several values, the curve from the easiest value to the hardest and the first value at which
// the error grew past its limit over the easiest one, the format cost more error than its
// limit over the same setting in the reference format, the float-vs-double deviation passed
// its limit, or the output or the truth broke (out of range, non-finite).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "pipeline/result_table.h"

namespace fxt {

// The stated limits (a spec's "stability" object; these defaults otherwise).
struct StabilityLimits {
  std::string errorMetric = "all.rmse";
  double errorGrowth = 0.05;  // error - error at the easiest value; V or linear color units
  double fpMax = 1e-3;        // fp.max: |GPU - double twin|, same units
  // error - the error of the same setting in the reference format (AO linear depth and float
  // normals, motion blur float velocity) at the same point: what the format alone costs.
  double formatCost = 0.005;
};

struct StabilityPoint {
  double value = 0.0;
  double error = 0.0, errorGrowth = 0.0, fpMax = 0.0, fpRms = 0.0;
  double formatCost = 0.0;  // NaN where the sweep has no reference-format row for the point
  double outOfRange = 0.0, truthNonFinite = 0.0;
  std::string reason;  // why this point is past its limit ("" when it holds)
};

struct StabilityCurve {
  std::string effect, tier, setting, format, family, axis;
  std::string fixed;  // the other parameters of the curve ("distance_m=1000"), "" when none
  std::string reference;  // the curve of the same setting in the reference format, as a key
  std::vector<StabilityPoint> points;  // easiest first
  int breaksAt = -1;                   // index of the first point past a limit, -1: holds
};

// The curves of every stress row of `rows` (rows of other scenes are left out).
[[nodiscard]] std::vector<StabilityCurve> stabilityCurves(const ResultTable& rows, const StabilityLimits& limits);

// stability.csv (long: one row per curve point) and stability_summary.md (one line per curve),
// both removed when `rows` hold no stress scene (a stale one must not pass for this run's).
void writeStabilityOutputs(const ResultTable& rows, const StabilityLimits& limits,
                           const std::filesystem::path& folder);

// The breaking point per tier and format (one table per effect: a row per family, axis and
// other axes, a column per tier and format), then one line per curve.
[[nodiscard]] std::string stabilityMarkdown(const std::vector<StabilityCurve>& curves, const StabilityLimits& limits);

}  // namespace fxt
