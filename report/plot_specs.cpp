#include "report/plot_specs.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "pipeline/result_table.h"
#include "report/run_folder.h"

namespace fxt::report {

namespace {

using nlohmann::json;

const json kTooltip = {{"signal",
                        "{'scene': datum.scene, 'effect': datum.effect, 'setting': datum.setting, "
                        "'radius': datum.radius, 'taps': datum.taps, 'truth': datum.truth, "
                        "'RMSE': format(datum.rmse, '.4g'), 'ms': format(datum.ms, '.4g')}"}};

std::optional<double> number(const json& row, const std::string& column) {
  const auto it = row.find(column);
  if (it == row.end() || !it->is_number()) return std::nullopt;
  const double v = it->get<double>();
  return std::isfinite(v) ? std::optional<double>(v) : std::nullopt;
}

// The fields every point carries.
json point(const json& row, std::size_t index) {
  json p = {{"i", index},
            {"scene", cellText(row, "scene_id")},
            {"effect", cellText(row, "effect")},
            {"tier", cellText(row, "tier")},
            {"setting", cellText(row, "setting")},
            {"truth", truthLabel(row)}};
  for (const auto& [field, column] : std::vector<std::pair<std::string, std::string>>{
           {"rmse", "all.rmse"}, {"ms", "ms"}, {"taps", "taps"}, {"radius", "radius"}}) {
    if (const auto v = number(row, column)) p[field] = *v;
  }
  return p;
}

json axis(const std::string& orient, const std::string& scale, const std::string& title) {
  return {{"orient", orient}, {"scale", scale}, {"title", title}, {"grid", true}};
}

json scale(const std::string& name, const std::string& type, const json& domain, const std::string& range) {
  json s = {{"name", name}, {"type", type}, {"domain", domain}, {"range", range}};
  if (type == "linear") s["zero"] = false;
  if (type == "linear" || type == "log") s["nice"] = true;
  return s;
}

json symbols(const std::string& data, const json& x, const json& y) {
  return {{"type", "symbol"},
          {"from", {{"data", data}}},
          {"encode",
           {{"update",
             {{"x", x},
              {"y", y},
              {"fill", {{"scale", "color"}, {"field", "scene"}}},
              {"shape", {{"scale", "shape"}, {"field", "tier"}}},
              {"size", {{"value", 60}}},
              {"opacity", {{"value", 0.85}}},
              {"cursor", {{"value", "pointer"}}},
              {"tooltip", kTooltip}}},
            {"hover", {{"size", {{"value", 160}}}}}}}};
}

json legends() {
  return json::array({{{"fill", "color"}, {"title", "scene"}}, {{"shape", "shape"}, {"title", "tier"}}});
}

json baseSpec(const std::string& description, const json& values, const std::string& filter) {
  json data = {{"name", "points"}, {"values", values}};
  if (!filter.empty()) data["transform"] = json::array({{{"type", "filter"}, {"expr", filter}}});
  return {{"$schema", "https://vega.github.io/schema/vega/v5.json"},
          {"description", description},
          {"width", 420},
          {"height", 260},
          {"padding", 5},
          {"autosize", {{"type", "pad"}}},
          {"data", json::array({data})}};
}

json colorScales(const std::string& data) {
  return json::array({scale("color", "ordinal", {{"data", data}, {"field", "scene"}, {"sort", true}}, "category"),
                      scale("shape", "ordinal", {{"data", data}, {"field", "tier"}, {"sort", true}}, "symbol")});
}

// y: the row's all-pixel RMSE on a log scale (errors span decades across scenes).
PlotSpec scatter(const std::string& id, const std::string& title, const json& values, const std::string& filter,
                 const std::string& xField, const std::string& xTitle, const std::string& xType, const std::string& yTitle) {
  json spec = baseSpec(title, values, filter + " && isValid(datum." + xField + ") && datum.rmse > 0");
  json scales = colorScales("points");
  scales.push_back(scale("x", xType, {{"data", "points"}, {"field", xField}}, "width"));
  scales.push_back(scale("y", "log", {{"data", "points"}, {"field", "rmse"}}, "height"));
  spec["scales"] = scales;
  spec["axes"] = json::array({axis("bottom", "x", xTitle), axis("left", "y", yTitle)});
  spec["legends"] = legends();
  spec["marks"] = json::array({symbols("points", {{"scale", "x"}, {"field", xField}}, {{"scale", "y"}, {"field", "rmse"}})});
  return {id, title, spec};
}

bool any(const json& values, const std::function<bool(const json&)>& pred) {
  return std::any_of(values.begin(), values.end(), pred);
}

}  // namespace

StderrHistogram stderrHistogram(const std::string& truth, const std::vector<float>& values, double top, int bins) {
  StderrHistogram h{truth, top / bins, std::vector<double>(static_cast<std::size_t>(bins), 0.0)};
  for (const float v : values) {
    if (!std::isfinite(v)) continue;
    const auto b = std::min(bins - 1, std::max(0, static_cast<int>(std::floor(v / h.binWidth))));
    h.counts[static_cast<std::size_t>(b)] += 1.0;
  }
  return h;
}

std::vector<PlotSpec> plotSpecs(const json& rows, const std::vector<StderrHistogram>& histograms) {
  json values = json::array();
  for (std::size_t i = 0; i < rows.size(); ++i) values.push_back(point(rows[i], i));
  const auto hasEffect = [&](const std::string& effect) {
    return any(values, [&](const json& p) { return p["effect"] == effect && p.contains("rmse"); });
  };
  std::vector<PlotSpec> plots;
  const std::string rmseTitle = "RMSE, all pixels (log)";
  if (hasEffect("ao")) {
    plots.push_back(scatter("plot-taps-ao", "AO: error vs taps", values, "datum.effect == 'ao'", "taps",
                            "taps (depth reads per pixel)", "linear", rmseTitle + ", visibility"));
    plots.push_back(scatter("plot-radius-ao", "AO: error vs radius", values, "datum.effect == 'ao'", "radius",
                            "radius (world units)", "linear", rmseTitle + ", visibility"));
  }
  if (hasEffect("motion_blur")) {
    plots.push_back(scatter("plot-taps-mb", "Motion blur: error vs taps", values, "datum.effect == 'motion_blur'",
                            "taps", "taps per pixel", "linear", rmseTitle + ", linear RGB"));
  }
  {
    // Per tier: one band per effect and tier.
    json spec = baseSpec("error per tier", values, "datum.rmse > 0");
    spec["data"][0]["transform"].push_back({{"type", "formula"}, {"as", "group"}, {"expr", "datum.effect + ' / ' + datum.tier"}});
    json scales = colorScales("points");
    scales.push_back({{"name", "x"}, {"type", "point"}, {"domain", {{"data", "points"}, {"field", "group"}, {"sort", true}}},
                      {"range", "width"}, {"padding", 0.5}});
    scales.push_back(scale("y", "log", {{"data", "points"}, {"field", "rmse"}}, "height"));
    spec["scales"] = scales;
    spec["axes"] = json::array({axis("bottom", "x", "effect / tier"), axis("left", "y", rmseTitle)});
    spec["axes"][0]["labelAngle"] = -30;
    spec["axes"][0]["labelAlign"] = "right";
    spec["legends"] = legends();
    spec["marks"] = json::array({symbols("points", {{"scale", "x"}, {"field", "group"}}, {{"scale", "y"}, {"field", "rmse"}})});
    plots.push_back({"plot-tier", "Error per tier", spec});
  }
  {
    // Per mask: a point per row and mask.
    json perMask = json::array();
    for (std::size_t i = 0; i < rows.size(); ++i) {
      for (const char* mask : {"all", "edges", "moving", "static"}) {
        const auto v = number(rows[i], std::string(mask) + ".rmse");
        if (!v || *v <= 0) continue;
        json p = point(rows[i], i);
        p["mask"] = mask;
        p["rmse"] = *v;
        p["group"] = p["effect"].get<std::string>() + " / " + mask;
        perMask.push_back(p);
      }
    }
    json spec = baseSpec("error per mask", perMask, "");
    json scales = colorScales("points");
    scales.push_back({{"name", "x"}, {"type", "point"}, {"domain", {{"data", "points"}, {"field", "group"}, {"sort", true}}},
                      {"range", "width"}, {"padding", 0.5}});
    scales.push_back(scale("y", "log", {{"data", "points"}, {"field", "rmse"}}, "height"));
    spec["scales"] = scales;
    spec["axes"] = json::array({axis("bottom", "x", "effect / mask"), axis("left", "y", "RMSE over the mask (log)")});
    spec["axes"][0]["labelAngle"] = -30;
    spec["axes"][0]["labelAlign"] = "right";
    spec["legends"] = legends();
    spec["marks"] = json::array({symbols("points", {{"scale", "x"}, {"field", "group"}}, {{"scale", "y"}, {"field", "rmse"}})});
    plots.push_back({"plot-mask", "Error per mask", spec});
  }
  {
    // Accuracy vs time: every row, and the front of each scene, effect and truth as a line
    // (pipeline's paretoFront: no other row both faster and more accurate).
    std::map<std::string, std::vector<std::size_t>> groups;
    for (std::size_t i = 0; i < rows.size(); ++i) groups[truthLabel(rows[i])].push_back(i);
    json front = json::array();
    for (const auto& [label, members] : groups) {
      std::vector<ResultRow> table;
      for (const std::size_t i : members) {
        ResultRow r;
        if (const auto e = number(rows[i], "all.rmse")) r.set("rmse", *e);
        if (const auto t = number(rows[i], "ms")) r.set("ms", *t);
        table.push_back(std::move(r));
      }
      for (const std::size_t k : paretoFront(table, "rmse", "ms")) {
        json p = point(rows[members[k]], members[k]);
        if (p.contains("rmse") && p.contains("ms")) front.push_back(p);
      }
    }
    json spec = baseSpec("accuracy vs time", values, "datum.rmse > 0 && datum.ms > 0");
    spec["data"].push_back({{"name", "front"}, {"values", front}});
    json scales = colorScales("points");
    scales.push_back(scale("x", "log", {{"data", "points"}, {"field", "ms"}}, "width"));
    scales.push_back(scale("y", "log", {{"data", "points"}, {"field", "rmse"}}, "height"));
    spec["scales"] = scales;
    spec["axes"] = json::array({axis("bottom", "x", "device time, ms (log)"), axis("left", "y", rmseTitle)});
    spec["legends"] = legends();
    spec["width"] = 560;
    spec["height"] = 340;
    json line = {{"type", "group"},
                 {"from", {{"facet", {{"name", "series"}, {"data", "front"}, {"groupby", "truth"}}}}},
                 {"marks", json::array({{{"type", "line"},
                                         {"from", {{"data", "series"}}},
                                         {"sort", {{"field", "datum.ms"}}},
                                         {"encode",
                                          {{"update",
                                            {{"x", {{"scale", "x"}, {"field", "ms"}}},
                                             {"y", {{"scale", "y"}, {"field", "rmse"}}},
                                             {"stroke", {{"scale", "color"}, {"field", "scene"}}},
                                             {"strokeWidth", {{"value", 1.5}}},
                                             {"strokeOpacity", {{"value", 0.7}}}}}}}}})}};
    spec["marks"] = json::array({line, symbols("points", {{"scale", "x"}, {"field", "ms"}}, {{"scale", "y"}, {"field", "rmse"}})});
    plots.push_back({"plot-pareto", "Accuracy vs time (lines: the Pareto front of each scene, effect and truth)", spec});
  }
  if (!histograms.empty()) {
    json bins = json::array();
    for (const auto& h : histograms) {
      double total = 0.0;
      for (const double c : h.counts) total += c;
      if (total <= 0) continue;
      for (std::size_t b = 0; b < h.counts.size(); ++b) {
        bins.push_back({{"truth", h.truth},
                        {"lo", static_cast<double>(b) * h.binWidth},
                        {"share", h.counts[b] / total},
                        {"count", h.counts[b]}});
      }
    }
    json spec = {{"$schema", "https://vega.github.io/schema/vega/v5.json"},
                 {"description", "per-pixel stderr of each truth"},
                 {"width", 560},
                 {"height", 260},
                 {"padding", 5},
                 {"data", json::array({{{"name", "bins"}, {"values", bins}}})},
                 {"scales", json::array({scale("x", "linear", {{"data", "bins"}, {"field", "lo"}}, "width"),
                                         scale("y", "linear", {{"data", "bins"}, {"field", "share"}}, "height"),
                                         scale("color", "ordinal", {{"data", "bins"}, {"field", "truth"}, {"sort", true}},
                                               "category")})},
                 {"axes", json::array({axis("bottom", "x", "per-pixel standard error of the truth (q)"),
                                       axis("left", "y", "share of surface pixels")})},
                 {"legends", json::array({{{"stroke", "color"}, {"title", "truth"}}})},
                 {"marks",
                  json::array({{{"type", "group"},
                                {"from", {{"facet", {{"name", "series"}, {"data", "bins"}, {"groupby", "truth"}}}}},
                                {"marks",
                                 json::array({{{"type", "line"},
                                               {"from", {{"data", "series"}}},
                                               {"sort", {{"field", "datum.lo"}}},
                                               {"encode",
                                                {{"update",
                                                  {{"x", {{"scale", "x"}, {"field", "lo"}}},
                                                   {"y", {{"scale", "y"}, {"field", "share"}}},
                                                   {"interpolate", {{"value", "step-after"}}},
                                                   {"stroke", {{"scale", "color"}, {"field", "truth"}}},
                                                   {"strokeWidth", {{"value", 1.5}}},
                                                   {"tooltip", {{"signal", "{'truth': datum.truth, 'stderr from': format(datum.lo, '.3g'), 'pixels': datum.count}"}}}}}}}}})}}})}};
    spec["scales"][0]["zero"] = true;
    spec["scales"][1]["zero"] = true;
    plots.push_back({"plot-stderr", "Ground truth: per-pixel standard error (histogram per truth)", spec});
  }
  return plots;
}

}  // namespace fxt::report
