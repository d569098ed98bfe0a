#include "pipeline/sweep_outputs.h"

#include <fmt/chrono.h>
#include <fmt/format.h>
#include <tbb/info.h>

#include <array>
#include <fstream>
#include <map>
#include <set>

#include "core/error.h"
#include "pipeline/stability_summary.h"

namespace fxt {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr std::array<const char*, 4> kMasks = {"all", "edges", "moving", "static"};

// The unit of a metric of `effect`'s rows: errors are in the effect's quantity.
std::string metricUnit(const std::string& effect, const std::string& metric) {
  const std::string q = effect == "ao" ? "visibility" : "linear RGB";
  static const std::set<std::string> inQuantity = {"rmse", "mae", "bias", "max", "p50", "p95", "p99",
                                                   "affine_rmse", "affine_offset", "screen_limit.rmse",
                                                   "screen_limit.bias", "shader_vs_heightfield.rmse",
                                                   "shader_vs_heightfield.bias"};
  static const std::set<std::string> squared = {"mse_noise_aware", "gt_variance", "decomposition.cross"};
  if (inQuantity.count(metric)) return q;
  if (squared.count(metric)) return q + "^2";
  if (metric == "psnr") return "dB";
  if (metric == "pixels") return "pixels";
  if (metric == "resolved") return "flag";
  if (metric == "taps_x_pixels") return "taps x pixels";
  if (metric.rfind("ms", 0) == 0) return "ms";
  return "1";  // ssim, flip, affine_gain, affine_explained
}

std::string formatSummaryTableImpl(const ResultTable& rows) {
  // "fit RMSE": after the best global gain and offset (how much of the error is calibration).
  std::string out = fmt::format("| {:<12} | {:<12} | {:<22} | {:>6} | {:>4} | {:>8} | {:>8} | {:>7} | {:>9} | {:>8} |\n",
                                "scene", "effect", "setting", "radius", "taps", "RMSE", "fit RMSE", "FLIP", "bias", "ms");
  out += "|--------------|--------------|------------------------|--------|------|----------|----------|"
         "---------|-----------|----------|\n";
  for (const auto& r : rows.rows()) {
    auto num = [&](const char* c, const char* f) {
      const auto v = r.number(c);
      return v && std::isfinite(*v) ? fmt::format(fmt::runtime(f), *v) : std::string("-");
    };
    out += fmt::format("| {:<12} | {:<12} | {:<22} | {:>6} | {:>4} | {:>8} | {:>8} | {:>7} | {:>9} | {:>8} |\n",
                       r.text("scene_id"), r.text("effect"), r.text("setting"), num("radius", "{:.3g}"),
                       r.text("taps"), num("all.rmse", "{:.5f}"), num("all.affine_rmse", "{:.5f}"),
                       num("all.flip", "{:.4f}"), num("all.bias", "{:+.5f}"), num("ms", "{:.2f}"));
  }
  return out;
}

std::string summaryMarkdown(const RunRecord& record, const SweepOutcome& o) {
  const Versions& v = record.versions;
  std::string md = fmt::format("# fxtruth {}\n\n", record.spec->name);
  md += fmt::format("{} rows ({} computed, {} reused from the store); ground truth: {} computed, {} "
                    "from the cache.\n\n",
                    o.rows.rows().size(), o.rowsComputed, o.rowsReused, o.truthComputed, o.truthReused);
  md += "Errors are over all pixels of the image (`all.*` columns; edges, moving and static pixels "
        "are in results.csv and results_long.csv). ms: device time of the shader passes, the median "
        "of the timing repeats.\n\n";
  md += formatSummaryTableImpl(o.rows);
  md += "\n## Accuracy vs time: the Pareto front per scene, effect and truth (RMSE vs ms)\n\n";
  md += formatSummaryTableImpl(o.pareto);
  const double t = std::max(o.totalSeconds, 1e-9);
  md += fmt::format("\n## Where the time went\n\n| part | seconds | share |\n|---|---|---|\n"
                    "| ground truth (G-buffers, integration) | {:.2f} | {:.0f}% |\n"
                    "| shaders (host wall time) | {:.2f} | {:.0f}% |\n| metrics | {:.2f} | {:.0f}% |\n"
                    "| total | {:.2f} | |\n",
                    o.groundTruthSeconds, 100 * o.groundTruthSeconds / t, o.shaderSeconds,
                    100 * o.shaderSeconds / t, o.metricSeconds, 100 * o.metricSeconds / t, o.totalSeconds);
  md += fmt::format("\n## Versions\n\nfxtruth {}, Embree {}, glslang {}, shaders {}, device {}, CPU {}\n",
                    v.fxtruth, v.embree, v.glslang, v.shadersHash, v.device, cpuModelName());
  return md;
}

ResultTable effectRows(const ResultTable& rows, const std::string& effect) {
  ResultTable out;
  for (const auto& r : rows.rows()) {
    if (r.text("effect") == effect) out.add(r);
  }
  return out;
}

}  // namespace

std::string isoUtc(std::chrono::system_clock::time_point t) {
  return fmt::format("{:%Y-%m-%dT%H:%M:%S}Z", std::chrono::floor<std::chrono::seconds>(t));
}

std::string cpuModelName() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) != 0) continue;
    const auto colon = line.find(':');
    if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
  }
  return "unknown";
}

ResultTable paretoTable(const ResultTable& rows) {
  ResultTable front;
  std::map<std::array<std::string, 3>, std::vector<ResultRow>> groups;
  for (const auto& r : rows.rows()) groups[{r.text("scene_id"), r.text("effect"), r.text("gt.key")}].push_back(r);
  for (const auto& [_, group] : groups) {
    for (std::size_t i : paretoFront(group, "all.rmse", "ms")) front.add(group[i]);
  }
  return front;
}

ResultTable longTable(const ResultTable& rows) {
  ResultTable out;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const auto& r : rows.rows()) {
    const std::string effect = r.text("effect");
    const auto add = [&](const std::string& mask, const std::string& metric, double value, double lo, double hi) {
      ResultRow l;
      l.set("row_key", r.text("row_key")).set("scene_id", r.text("scene_id")).set("scene", r.text("scene"));
      l.set("effect", effect).set("tier", r.text("tier")).set("setting", r.text("setting"));
      l.set("radius", r.number("radius").value_or(nan)).set("gt.key", r.text("gt.key"));
      l.set("mask", mask).set("metric", metric).set("value", value).set("lo", lo).set("hi", hi);
      l.set("unit", metricUnit(effect, metric));
      out.add(std::move(l));
    };
    for (const auto& [name, cell] : r.cells()) {
      const auto dot = name.find('.');
      const std::string prefix = name.substr(0, dot);
      const bool masked = dot != std::string::npos &&
                          std::find(kMasks.begin(), kMasks.end(), prefix) != kMasks.end();
      const std::string metric = masked ? name.substr(dot + 1) : name;
      if (masked) {
        if (metric.ends_with("_lo") || metric.ends_with("_hi")) continue;  // the interval of its metric
        double value = nan;
        if (const auto* b = std::get_if<bool>(&cell)) value = *b ? 1.0 : 0.0;
        if (const auto n = r.number(name)) value = *n;
        double lo = nan, hi = nan;
        if (metric == "mse_noise_aware") {
          lo = r.number(name + "_lo").value_or(nan);
          hi = r.number(name + "_hi").value_or(nan);
        }
        add(prefix, metric, value, lo, hi);
      } else if (name == "ms") {
        add("all", "ms", *r.number("ms"), r.number("ms.min").value_or(nan), r.number("ms.max").value_or(nan));
      } else if ((name.rfind("ms.", 0) == 0 && name != "ms.min" && name != "ms.max") || name == "taps_x_pixels" ||
                 name.rfind("screen_limit.", 0) == 0 || name.rfind("shader_vs_heightfield.", 0) == 0 ||
                 name == "decomposition.cross") {
        add("all", name, r.number(name).value_or(nan), nan, nan);
      }
    }
  }
  return out;
}

json runJson(const RunRecord& record, const SweepOutcome& o) {
  const Versions& v = record.versions;
  json j;
  j["spec_name"] = record.spec->name;
  j["spec"] = record.spec->source;
  j["command_line"] = record.options->commandLine;
  j["versions"] = {{"fxtruth", v.fxtruth}, {"embree", v.embree}, {"glslang", v.glslang}, {"shaders", v.shadersHash}};
  j["device"] = v.device;
  j["cpu"] = cpuModelName();
  j["threads"] = tbb::info::default_concurrency();
  j["started_utc"] = isoUtc(record.started);
  j["finished_utc"] = isoUtc(record.finished);
  j["seconds"] = {{"total", o.totalSeconds}, {"ground_truth", o.groundTruthSeconds},
                  {"shaders", o.shaderSeconds}, {"metrics", o.metricSeconds}};
  j["rows"] = {{"total", o.rows.rows().size()}, {"computed", o.rowsComputed}, {"reused", o.rowsReused}};
  j["truth"] = {{"computed", o.truthComputed}, {"reused", o.truthReused}};
  j["scenes"] = json::array();
  for (const auto& s : record.plan->scenes) {
    j["scenes"].push_back({{"id", s.id}, {"name", s.scene.name}, {"source", s.source},
                           {"resolution", {s.scene.resolution.x, s.scene.resolution.y}},
                           {"ao", s.ao}, {"motion_blur", s.motionBlur}, {"skipped", s.skipped},
                           {"notes", s.scene.notes}});
  }
  j["output"] = record.options->output.string();
  j["cache"] = record.options->cache.string();
  return j;
}

void writeSweepOutputs(const RunRecord& record, const SweepOutcome& outcome) {
  const fs::path& out = record.options->output;
  fs::create_directories(out);
  const json run = runJson(record, outcome);
  outcome.rows.writeCsv(out / "results.csv");
  for (const char* effect : {"ao", "motion_blur"}) {
    const ResultTable rows = effectRows(outcome.rows, effect);
    const fs::path path = out / fmt::format("results_{}.csv", effect);
    if (!rows.rows().empty()) {
      rows.writeCsv(path);
    } else {
      std::error_code ec;
      fs::remove(path, ec);  // a stale table of an earlier run must not pass for this one's
    }
  }
  longTable(outcome.rows).writeCsv(out / "results_long.csv");
  outcome.rows.writeJson(out / "results.json", run);
  writeTextAtomically(out / "run.json", run.dump(2) + "\n");
  outcome.pareto.writeCsv(out / "pareto.csv");
  writeTextAtomically(out / "summary.md", summaryMarkdown(record, outcome));
  writeStabilityOutputs(outcome.rows, record.spec ? record.spec->stability : StabilityLimits{}, out);
}

std::string formatSummaryTable(const ResultTable& rows) { return formatSummaryTableImpl(rows); }

}  // namespace fxt
