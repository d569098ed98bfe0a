// The report's plots, declared as Vega 5 specs (data, marks, scales; Vega draws them): error
// vs taps, vs radius, per tier, per mask, accuracy vs time with the Pareto front per scene,
// effect and truth, and the truths' per-pixel stderr histograms. Points carry their row's
// index ("i") so the page can open the row on a click; hover shows the setting.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace fxt::report {

struct PlotSpec {
  std::string id;     // element id on the page ("plot-taps-ao")
  std::string title;  // heading above the plot
  nlohmann::json spec;
};

// One histogram of a truth's per-pixel stderr over its surface pixels.
struct StderrHistogram {
  std::string truth;  // label: scene, effect, radius, budget
  double binWidth = 0.0;
  std::vector<double> counts;  // bin b covers [b, b+1) * binWidth
};

// `rows`: results.json's rows (index = position). Plots without data (no AO rows for the AO
// plots) are left out.
std::vector<PlotSpec> plotSpecs(const nlohmann::json& rows, const std::vector<StderrHistogram>& histograms);

// Bins a truth's stderr plane (non-finite values, the sky, left out) into `bins` bins of
// [0, top); values >= top land in the last bin.
StderrHistogram stderrHistogram(const std::string& truth, const std::vector<float>& stderrValues, double top, int bins);

}  // namespace fxt::report
