// What a gate leaves for CI (docs/gate.md): junit.xml (a testcase per row; a failure names the
// metric, baseline, candidate, delta and tolerance), summary.md (for a CI step summary: the
// verdict, counts, the worst rows first), verdict.json (everything, for tools), heatmaps/.
#pragma once

#include <filesystem>
#include <string>

#include "pipeline/gate.h"

namespace fxt {

std::string gateJunitXml(const GateVerdict& verdict, const std::string& suite);
std::string gateSummaryMarkdown(const GateVerdict& verdict, const std::string& title);
nlohmann::json gateVerdictJson(const GateVerdict& verdict);

// Writes the three files under `folder` (atomically each).
void writeGateReports(const GateVerdict& verdict, const std::string& name, const std::filesystem::path& folder);

}  // namespace fxt
