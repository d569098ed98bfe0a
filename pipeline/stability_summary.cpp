#include "pipeline/stability_summary.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "scenes/stress_scene.h"

namespace fxt {

namespace fs = std::filesystem;

namespace {

// The production formats of a row, as one word: "d24-reversed+oct8", "unorm8", "linear".
std::string formatOf(const ResultRow& row) {
  if (row.text("effect") == "motion_blur") return row.text("velocity_encoding");
  std::string f = row.text("depth_format");
  if (row.text("reversed_z") == "true") f += "-reversed";
  if (row.text("normal_encoding") == "oct8") f += "+oct8";
  return f;
}

// A setting's label without its format knobs: the key of its reference-format twin.
std::string withoutFormatKnobs(const std::string& label) {
  std::string out;
  std::size_t start = 0;
  while (start <= label.size()) {
    const std::size_t space = label.find(' ', start);
    const std::string word = label.substr(start, space == std::string::npos ? std::string::npos : space - start);
    const bool format = word.rfind("depth_format=", 0) == 0 || word.rfind("reversed_z=", 0) == 0 ||
                        word.rfind("normal_encoding=", 0) == 0 || word.rfind("velocity_encoding=", 0) == 0;
    if (!format && !word.empty()) out += (out.empty() ? "" : " ") + word;
    if (space == std::string::npos) break;
    start = space + 1;
  }
  return out;
}

struct StressRow {
  const ResultRow* row;
  StressPoint point;
};

double numberOr(const ResultRow& row, const std::string& column, double fallback) {
  const auto v = row.number(column);
  return v ? *v : fallback;
}

}  // namespace

std::vector<StabilityCurve> stabilityCurves(const ResultTable& rows, const StabilityLimits& limits) {
  // Rows of one effect, setting and family, whose parameters may vary.
  std::map<std::string, std::vector<StressRow>> groups;
  for (const ResultRow& row : rows.rows()) {
    const std::string scene = row.text("scene");
    if (!isStressSceneName(scene)) continue;
    StressPoint point = parseStressName(scene);
    // One truth budget and AO radius per group: another budget or radius is another truth.
    groups[fmt::format("{}\n{}\n{}\n{}\n{}\n{}", row.text("effect"), row.text("setting"), formatOf(row),
                       row.text("radius"), row.text("gt.budget"), point.family)]
        .push_back({&row, std::move(point)});
  }
  std::vector<StabilityCurve> curves;
  for (auto& [key, members] : groups) {
    const StressFamily& family = stressFamily(members.front().point.family);
    // Every parameter is a coordinate (those a name leaves out at their fallback, the image
    // size as rendered), so that scenes from different spec entries meet on shared curves.
    for (auto& m : members) {
      for (const auto& p : family.parameters) m.point.values.try_emplace(p.name, m.point.value(p.name));
      m.point.values["width_px"] = numberOr(*m.row, "width", m.point.values["width_px"]);
      m.point.values["height_px"] = numberOr(*m.row, "height", m.point.values["height_px"]);
    }
    std::vector<std::string> axes;
    std::map<std::string, double> usual;  // the fallback where a row has it, else the commonest value
    for (const auto& p : family.parameters) {
      std::map<double, int> counts;
      for (const auto& m : members) ++counts[m.point.values.at(p.name)];
      if (counts.size() < 2) continue;  // a parameter that never varies is no axis
      axes.push_back(p.name);
      usual[p.name] = counts.count(p.fallback)
                          ? p.fallback
                          : std::max_element(counts.begin(), counts.end(), [](const auto& a, const auto& b) {
                              return a.second < b.second;
                            })->first;
    }
    for (const std::string& axis : axes) {
      bool smallerHarder = false;
      for (const auto& p : family.parameters) {
        if (p.name == axis) smallerHarder = p.harderWhenSmaller;
      }
      // One curve per combination of the other axes' values; it names those not at their usual.
      std::map<std::string, std::vector<const StressRow*>> byFixed;
      for (const auto& m : members) {
        std::string fixed;
        for (const std::string& p : axes) {
          const double v = m.point.values.at(p);
          if (p != axis && v != usual.at(p)) fixed += (fixed.empty() ? "" : " ") + p + "=" + fmt::format("{}", v);
        }
        byFixed[fixed].push_back(&m);
      }
      for (auto& [fixed, curveRows] : byFixed) {
        if (curveRows.size() < 2) continue;
        std::stable_sort(curveRows.begin(), curveRows.end(), [&](const StressRow* a, const StressRow* b) {
          const double va = a->point.values.at(axis), vb = b->point.values.at(axis);
          return smallerHarder ? va > vb : va < vb;
        });
        // Two names for one point (a value given that equals the fallback): the first one.
        curveRows.erase(std::unique(curveRows.begin(), curveRows.end(),
                                    [&](const StressRow* a, const StressRow* b) {
                                      return a->point.values.at(axis) == b->point.values.at(axis);
                                    }),
                        curveRows.end());
        if (curveRows.size() < 2) continue;
        StabilityCurve c;
        const ResultRow& first = *curveRows.front()->row;
        c.effect = first.text("effect"), c.tier = first.text("tier"), c.setting = first.text("setting");
        c.format = formatOf(first), c.family = family.name, c.axis = axis, c.fixed = fixed;
        c.reference = fmt::format("{}\n{}\n{}\n{}\n{}\n{}\n{}", c.effect, withoutFormatKnobs(c.setting), first.text("radius"),
                                  first.text("gt.budget"), c.family, c.axis, c.fixed);
        const double easiest = numberOr(first, limits.errorMetric, std::nan(""));
        for (const StressRow* r : curveRows) {
          StabilityPoint p;
          p.value = r->point.values.at(axis);
          p.error = numberOr(*r->row, limits.errorMetric, std::nan(""));
          p.errorGrowth = p.error - easiest;
          p.fpMax = numberOr(*r->row, "fp.max", std::nan(""));
          p.fpRms = numberOr(*r->row, "fp.rms", std::nan(""));
          p.outOfRange = numberOr(*r->row, "output.out_of_range", 0.0);
          p.truthNonFinite = numberOr(*r->row, "gt.nonfinite", 0.0);
          c.points.push_back(std::move(p));
        }
        curves.push_back(std::move(c));
      }
    }
  }
  // What each format costs over the reference format at the same point, then the verdicts.
  std::map<std::string, const StabilityCurve*> references;
  for (const auto& c : curves) {
    if (c.format == "linear" || c.format == "float") references.emplace(c.reference, &c);
  }
  for (auto& c : curves) {
    const auto ref = references.find(c.reference);
    for (auto& p : c.points) {
      p.formatCost = std::nan("");
      if (ref == references.end()) continue;
      for (const auto& q : ref->second->points) {
        if (q.value == p.value) p.formatCost = p.error - q.error;
      }
    }
    for (std::size_t i = 0; i < c.points.size(); ++i) {
      StabilityPoint& p = c.points[i];
      std::vector<std::string> why;
      if (p.outOfRange > 0) why.push_back(fmt::format("{} px out of range", p.outOfRange));
      if (p.truthNonFinite > 0) why.push_back(fmt::format("truth non-finite at {} px", p.truthNonFinite));
      if (!std::isfinite(p.error)) why.push_back(limits.errorMetric + " not finite");
      if (p.errorGrowth > limits.errorGrowth) {
        why.push_back(fmt::format("{} +{:.3g} > {:.3g}", limits.errorMetric, p.errorGrowth, limits.errorGrowth));
      }
      if (p.formatCost > limits.formatCost) {
        why.push_back(fmt::format("format +{:.3g} > {:.3g}", p.formatCost, limits.formatCost));
      }
      if (!(p.fpMax <= limits.fpMax)) why.push_back(fmt::format("fp.max {:.3g} > {:.3g}", p.fpMax, limits.fpMax));
      for (const auto& w : why) p.reason += (p.reason.empty() ? "" : "; ") + w;
      if (!p.reason.empty() && c.breaksAt < 0) c.breaksAt = static_cast<int>(i);
    }
  }
  std::stable_sort(curves.begin(), curves.end(), [](const StabilityCurve& a, const StabilityCurve& b) {
    return std::tie(a.effect, a.family, a.axis, a.fixed, a.tier, a.format) <
           std::tie(b.effect, b.family, b.axis, b.fixed, b.tier, b.format);
  });
  return curves;
}

std::string breakingPointTable(const std::vector<StabilityCurve>& curves) {
  std::string md;
  for (const char* effect : {"ao", "motion_blur"}) {
    // Columns: tier x format; rows: family, axis and the other axes; cells: the breaking point.
    std::vector<std::pair<std::string, std::string>> columns;
    std::vector<std::string> rows;
    std::map<std::pair<std::string, std::pair<std::string, std::string>>, std::string> cells;
    for (const auto& c : curves) {
      if (c.effect != effect) continue;
      const auto column = std::pair{c.tier, c.format};
      if (std::find(columns.begin(), columns.end(), column) == columns.end()) columns.push_back(column);
      const std::string row = fmt::format("| {} | {} | {} |", c.family, c.axis, c.fixed);
      if (std::find(rows.begin(), rows.end(), row) == rows.end()) rows.push_back(row);
      std::string cell = "holds";
      if (c.breaksAt >= 0) {
        const auto& p = c.points[static_cast<std::size_t>(c.breaksAt)];
        const std::string& r = p.reason;
        const char* why = r.find("out of range") != std::string::npos ? "range"
                          : r.find("truth") != std::string::npos    ? "truth"
                          : r.find("fp.max") != std::string::npos   ? "fp"
                          : r.find("format") == 0                   ? "format"
                                                                    : "error";
        cell = fmt::format("{} ({})", p.value, why);
      }
      cells[{row, column}] = cell;
    }
    if (columns.empty()) continue;
    std::sort(columns.begin(), columns.end());
    md += fmt::format("\n{}: the breaking point per tier and format (holds: none up to the hardest value)\n\n| family | axis | other parameters |", effect);
    for (const auto& [tier, format] : columns) md += fmt::format(" {} {} |", tier, format);
    md += "\n|---|---|---|";
    for (std::size_t i = 0; i < columns.size(); ++i) md += "---|";
    md += "\n";
    for (const auto& row : rows) {
      md += row;
      for (const auto& column : columns) {
        const auto it = cells.find({row, column});
        md += " " + (it == cells.end() ? std::string() : it->second) + " |";
      }
      md += "\n";
    }
  }
  return md;
}

std::string stabilityMarkdown(const std::vector<StabilityCurve>& curves, const StabilityLimits& limits) {
  std::string md = fmt::format(
      "Breaking points: along each axis from its easiest value to its hardest, the first value at which {} "
      "grew by more than {} over the easiest, the format cost more than {} of it over the same setting in the "
      "reference format (AO linear depth and float normals, motion blur float velocity), fp.max "
      "(|GPU - double twin|) passed {}, or the output left its range or the truth was not finite.\n\n",
      limits.errorMetric, limits.errorGrowth, limits.formatCost, limits.fpMax);
  md += "Why: error (the error grew), format (the format cost), fp (float vs double), range (output out of "
        "range), truth (not finite).\n";
  md += breakingPointTable(curves);
  md += "\nEvery curve:\n\n";
  md += "| effect | tier | format | family | axis | other parameters | curve (easy to hard) | breaks at | why | error there | format cost there | fp.max there |\n";
  md += "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  const auto cost = [](const StabilityPoint& p) {
    return std::isfinite(p.formatCost) ? fmt::format("{:+.3g}", p.formatCost) : std::string();
  };
  for (const auto& c : curves) {
    const auto& front = c.points.front();
    const auto& back = c.points.back();
    const std::string curve = fmt::format("{} .. {}", front.value, back.value);
    if (c.breaksAt < 0) {
      md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | holds | | {:.3g} | {} | {:.3g} |\n", c.effect, c.tier,
                        c.format, c.family, c.axis, c.fixed, curve, back.error, cost(back), back.fpMax);
    } else {
      const auto& p = c.points[static_cast<std::size_t>(c.breaksAt)];
      md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.3g} | {} | {:.3g} |\n", c.effect, c.tier,
                        c.format, c.family, c.axis, c.fixed, curve, p.value, p.reason, p.error, cost(p), p.fpMax);
    }
  }
  return md;
}

void writeStabilityOutputs(const ResultTable& rows, const StabilityLimits& limits, const fs::path& folder) {
  const std::vector<StabilityCurve> curves = stabilityCurves(rows, limits);
  const fs::path csv = folder / "stability.csv", md = folder / "stability_summary.md";
  if (curves.empty()) {
    std::error_code ec;
    fs::remove(csv, ec);
    fs::remove(md, ec);
    return;
  }
  ResultTable table;
  for (const auto& c : curves) {
    for (std::size_t i = 0; i < c.points.size(); ++i) {
      const auto& p = c.points[i];
      ResultRow r;
      r.set("effect", c.effect).set("tier", c.tier).set("setting", c.setting).set("format", c.format);
      r.set("family", c.family).set("axis", c.axis).set("fixed", c.fixed).set("value", p.value);
      r.set("step", static_cast<std::int64_t>(i));
      r.set("error_metric", limits.errorMetric).set("error", p.error).set("error_growth", p.errorGrowth);
      r.set("format_cost", p.formatCost);
      r.set("fp.max", p.fpMax).set("fp.rms", p.fpRms);
      r.set("output.out_of_range", p.outOfRange).set("gt.nonfinite", p.truthNonFinite);
      r.set("past_limit", !p.reason.empty()).set("reason", p.reason);
      r.set("breaking_point", c.breaksAt == static_cast<int>(i));
      table.add(std::move(r));
    }
  }
  table.writeCsv(csv);
  writeTextAtomically(md, "# Stability: breaking points\n\n" + stabilityMarkdown(curves, limits));
}

}  // namespace fxt
