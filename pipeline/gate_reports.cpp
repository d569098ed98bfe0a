#include "pipeline/gate_reports.h"

#include <fmt/format.h>

#include <cmath>
#include <map>

namespace fxt {

using nlohmann::json;

namespace {

std::string xmlEscape(const std::string& s) {
  std::string out;
  for (unsigned char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        // XML 1.0 has no other control characters: a name from a file cannot break the document.
        if (c < 0x20 && c != '\t' && c != '\n' && c != '\r') {
          out += '?';
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  return out;
}

std::string mdEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|' || c == '<' || c == '>' || c == '`' || c == '*' || c == '[' || c == ']') out += '\\';
    out += c == '\n' ? ' ' : c;
  }
  return out;
}

std::string num(double v) {
  if (std::isnan(v)) return "-";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return fmt::format("{:.6g}", v);
}

std::string checkText(const GateCheck& c) {
  return fmt::format("{} {}.{}: baseline {}, candidate {}, delta {:+.6g} (noise allowance {}), tolerance {}",
                     c.kind, c.mask, c.metric, num(c.baseline), num(c.candidate), c.growth, num(c.noise),
                     num(c.failLimit));
}

const char* levelName(Limit::Level l) {
  return l == Limit::Level::Fail ? "fail" : l == Limit::Level::Warn ? "warn" : "pass";
}

}  // namespace

std::string gateJunitXml(const GateVerdict& v, const std::string& suite) {
  std::string cases;
  int failures = 0, skipped = 0;
  for (const auto& r : v.rows) {
    const std::string cls = xmlEscape(r.row.text("scene_id") + "." + r.row.text("effect"));
    cases += fmt::format("    <testcase classname=\"{}\" name=\"{}\" time=\"{:.6f}\">\n", cls, xmlEscape(r.id),
                         r.row.number("ms").value_or(0.0) * 1e-3);
    if (r.status == GateStatus::Fail) {
      ++failures;
      std::string first, body;
      for (const auto& c : r.checks) {
        if (c.level != Limit::Level::Fail) continue;
        if (first.empty()) first = checkText(c);
        body += checkText(c) + "\n";
      }
      cases += fmt::format("      <failure message=\"{}\" type=\"regression\">{}</failure>\n", xmlEscape(first),
                           xmlEscape(body));
    } else if (r.status == GateStatus::New) {
      ++skipped;
      cases += "      <skipped message=\"no baseline row: approve it to gate it\"/>\n";
    }
    std::string out;
    for (const auto& c : r.checks) {
      if (c.level == Limit::Level::Warn) out += "warn: " + checkText(c) + "\n";
    }
    for (const auto& n : r.notes) out += "note: " + n + "\n";
    if (!out.empty()) cases += "      <system-out>" + xmlEscape(out) + "</system-out>\n";
    cases += "    </testcase>\n";
  }
  return fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"fxtruth gate\" tests=\"{0}\" "
      "failures=\"{1}\" skipped=\"{2}\">\n  <testsuite name=\"{3}\" tests=\"{0}\" failures=\"{1}\" "
      "skipped=\"{2}\" errors=\"0\">\n{4}  </testsuite>\n</testsuites>\n",
      v.rows.size(), failures, skipped, xmlEscape(suite), cases);
}

std::string gateSummaryMarkdown(const GateVerdict& v, const std::string& title) {
  const char* badge = v.status == GateStatus::Fail ? "FAIL" : v.status == GateStatus::Warn ? "WARN" : "PASS";
  std::string md = fmt::format("## fxtruth gate: {} ({})\n\n", badge, mdEscape(title));
  md += fmt::format("{} rows: {} pass, {} warn, {} fail, {} without a baseline row.\n\n", v.rows.size(), v.passed,
                    v.warned, v.failed, v.fresh);
  for (const auto& n : v.notes) md += "- note: " + mdEscape(n) + "\n";
  std::map<std::string, int> rowNotes;
  for (const auto& r : v.rows) {
    for (const auto& n : r.notes) ++rowNotes[n];
  }
  for (const auto& [n, count] : rowNotes) md += fmt::format("- {} rows: {}\n", count, mdEscape(n));
  if (!v.notInPlan.empty()) md += fmt::format("- {} baseline rows were not made by this run\n", v.notInPlan.size());
  if (!v.notes.empty() || !v.notInPlan.empty() || !rowNotes.empty()) md += "\n";
  md += "Worst rows first. A truth check fails when a metric grows past its tolerance by more than the "
        "ground truth's noise allows; an output check when the image moved from the baseline's.\n\n";
  md += "| verdict | row | check | baseline | candidate | delta | tolerance | ms (base / cand) |\n";
  md += "|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : v.rows) {
    const GateCheck* worst = nullptr;
    for (const auto& c : r.checks) {
      if (c.kind == "time" && c.level == Limit::Level::Pass) continue;
      if (!worst || static_cast<int>(c.level) > static_cast<int>(worst->level) ||
          (c.level == worst->level && std::isfinite(c.failLimit) && c.failLimit > 0 &&
           (!std::isfinite(worst->failLimit) || c.growth / c.failLimit > worst->growth / worst->failLimit))) {
        worst = &c;
      }
    }
    const GateCheck* time = nullptr;
    for (const auto& c : r.checks) {
      if (c.kind == "time") time = &c;
    }
    const std::string ms = time ? num(time->baseline) + " / " + num(time->candidate) : "-";
    if (!worst) {
      md += fmt::format("| {} | {} | - | - | - | - | - | {} |\n", gateStatusName(r.status), mdEscape(r.id), ms);
      continue;
    }
    md += fmt::format("| {} | {} | {} {}.{} | {} | {} | {:+.3g} | {} | {} |\n", gateStatusName(r.status), mdEscape(r.id),
                      worst->kind, worst->mask, worst->metric, num(worst->baseline), num(worst->candidate),
                      worst->growth, num(worst->failLimit), ms);
  }
  return md;
}

json gateVerdictJson(const GateVerdict& v) {
  json rows = json::array();
  for (const auto& r : v.rows) {
    json checks = json::array();
    for (const auto& c : r.checks) {
      const auto n = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
      checks.push_back({{"kind", c.kind}, {"mask", c.mask}, {"metric", c.metric}, {"baseline", n(c.baseline)},
                        {"candidate", n(c.candidate)}, {"delta", n(c.growth)}, {"noise", n(c.noise)},
                        {"warn_limit", n(c.warnLimit)}, {"fail_limit", n(c.failLimit)}, {"level", levelName(c.level)}});
    }
    rows.push_back({{"id", r.id}, {"row_key", r.row.text("row_key")}, {"status", gateStatusName(r.status)},
                    {"checks", checks}, {"notes", r.notes}, {"heatmap", r.heatmap}});
  }
  return {{"status", gateStatusName(v.status)}, {"passed", v.passed}, {"warned", v.warned}, {"failed", v.failed},
          {"new", v.fresh}, {"notes", v.notes}, {"not_in_plan", v.notInPlan}, {"rows", rows}};
}

void writeGateReports(const GateVerdict& verdict, const std::string& name, const std::filesystem::path& folder) {
  std::filesystem::create_directories(folder);
  writeTextAtomically(folder / "junit.xml", gateJunitXml(verdict, name));
  writeTextAtomically(folder / "summary.md", gateSummaryMarkdown(verdict, name));
  writeTextAtomically(folder / "verdict.json", gateVerdictJson(verdict).dump(1) + "\n");
}

}  // namespace fxt
