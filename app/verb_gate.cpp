// `fxtruth gate` and `fxtruth baseline create|update|approve`: a verdict on a shader change
// against an approved baseline and tolerances (docs/gate.md). Exit 0 pass (warnings included),
// 1 regression, 2 bad input, 3 internal error.
#include <fmt/format.h>

#include <chrono>
#include <memory>
#include <optional>

#include "app/resolution_option.h"
#include "app/report_line.h"
#include "app/verbs.h"
#include "core/error.h"
#include "pipeline/baseline.h"
#include "pipeline/gate.h"
#include "pipeline/gate_reports.h"
#include "pipeline/sweep_outputs.h"
#include "pipeline/sweep_runner.h"

namespace fxt::app {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct GateArgs {
  std::string spec;  // empty: the spec the baseline was made from
  std::string baseline;
  std::string tolerances;  // empty: the built-in ones
  std::string output = "out/gate";
  std::string cache;  // empty: OUTPUT/cache
  std::vector<int> resolution;
  std::vector<std::string> filter;
  bool gateTime = false;
  bool noReport = false;
  std::string gateDir;  // approve: the gate's output folder
};

RunOptions runOptionsOf(const GateArgs& a, const GlobalOptions& global) {
  RunOptions o;
  o.output = a.output;
  o.cache = a.cache.empty() ? o.output / "cache" : fs::path(a.cache);
  o.device = global.device;
  o.shaders = global.shaders;
  o.images = false;
  o.commandLine = global.commandLine;
  o.filter = parsePlanFilter(a.filter);
  o.scenes = sceneLoadOptions(global);
  return o;
}

SweepSpec specOf(const GateArgs& a, const Baseline* baseline) {
  SweepSpec spec;
  if (!a.spec.empty()) {
    spec = loadSweepSpec(a.spec);
  } else if (baseline && baseline->meta.contains("spec")) {
    spec = parseSweepSpec(baseline->meta["spec"].dump(), fs::path(a.baseline) / "baseline.json: meta.spec");
  } else {
    throw makeError("give a sweep spec (the baseline at {} records none)", a.baseline);
  }
  if (const auto r = resolutionFrom(a.resolution)) spec.resolution = *r;
  return spec;
}

json baselineMeta(const SweepSpec& spec, const Versions& v, const RunOptions& o) {
  json meta;
  meta["spec"] = spec.source;
  if (spec.resolution) meta["spec"]["resolution"] = {spec.resolution->x, spec.resolution->y};
  meta["versions"] = {{"fxtruth", v.fxtruth}, {"embree", v.embree}, {"glslang", v.glslang},
                      {"device", v.device}, {"shaders", v.shadersHash}};
  meta["created_utc"] = isoUtc(std::chrono::system_clock::now());
  meta["command_line"] = o.commandLine;
  return meta;
}

// create and update: run the spec with the current shaders and write their rows and outputs.
int runBaselineMake(const GateArgs& a, const GlobalOptions& global, bool update) {
  const fs::path dir = a.baseline;
  std::error_code ec;
  std::optional<Baseline> previous;
  if (update) {
    previous = loadBaseline(dir);
  } else if (fs::exists(dir / "baseline.json", ec)) {
    throw makeError("{}: a baseline is already there: `fxtruth baseline update` changes it", dir.string());
  }
  const SweepSpec spec = specOf(a, previous ? &*previous : nullptr);
  RunOptions options = runOptionsOf(a, global);
  BaselineWriter writer(dir);
  const SweepOutcome outcome =
      runSweep(spec, options, [&](const RowContext& row) { writer.add(row.row, row.candidate); });
  const std::size_t made = writer.size();
  if (previous) writer.keep(*previous, dir);
  writer.commit(baselineMeta(spec, outcome.versions, options));
  if (!global.quiet) {
    fmt::print("baseline {}: {} rows {} ({} in all), shaders {} on {}\n", dir.string(), made,
               update ? "updated" : "written", writer.size(), outcome.versions.shadersHash, outcome.versions.device);
  }
  return 0;
}

int runBaselineApprove(const GateArgs& a, const GlobalOptions& global) {
  const fs::path dir = a.baseline, from = fs::path(a.gateDir) / "candidate";
  const Baseline candidate = loadBaseline(from);
  std::optional<Baseline> previous;
  std::error_code ec;
  if (fs::exists(dir / "baseline.json", ec)) previous = loadBaseline(dir);
  const PlanFilter filter = parsePlanFilter(a.filter);
  BaselineWriter writer(dir);
  std::size_t approved = 0;
  for (const auto& [id, entry] : candidate.entries) {
    if (!filterMatchesRow(filter, entry.row)) continue;
    writer.add(entry.row, loadBaselineImage(from, entry));
    ++approved;
  }
  if (approved == 0) throw makeError("{}: no candidate row matches --filter {}", from.string(), filter.describe());
  if (previous) writer.keep(*previous, dir);
  json meta = candidate.meta;
  meta["approved_from"] = fs::absolute(a.gateDir).string();
  writer.commit(meta);
  if (!global.quiet) fmt::print("baseline {}: {} rows approved ({} in all)\n", dir.string(), approved, writer.size());
  return 0;
}

int runGate(const GateArgs& a, const GlobalOptions& global) {
  const Baseline baseline = loadBaseline(a.baseline);
  GateOptions gate;
  gate.baseline = a.baseline;
  if (!a.tolerances.empty()) gate.tolerances = loadTolerances(a.tolerances);
  gate.gateTime = a.gateTime;
  gate.output = a.output;
  const SweepSpec spec = specOf(a, &baseline);
  const RunOptions options = runOptionsOf(a, global);
  GateJudge judge(gate, baseline);
  const SweepOutcome outcome = runSweep(spec, options, [&](const RowContext& row) { judge(row); });
  const GateVerdict verdict = judge.finish(outcome.versions, options.filter);
  writeGateReports(verdict, spec.name, gate.output);
  std::optional<report::ReportSummary> written;
  if (!a.noReport) written = report::writeReport(gate.output, {a.baseline, options.cache});
  if (!global.quiet) {
    fmt::print("{}", gateSummaryMarkdown(verdict, spec.name));
    fmt::print("\n-> {}/junit.xml, summary.md, verdict.json{}; candidate/ for `fxtruth baseline approve`\n",
               gate.output.string(), verdict.failed ? ", heatmaps/" : "");
    if (written) printReportWritten(*written);
  }
  return verdict.status == GateStatus::Fail ? 1 : 0;
}

void addCommonOptions(CLI::App* cmd, GateArgs& a, bool withSpec) {
  if (withSpec) cmd->add_option("spec", a.spec, "Sweep spec (default: the one the baseline was made from)");
  cmd->add_option("-b,--baseline", a.baseline, "Baseline folder")->required();
  cmd->add_option("-o,--output", a.output, "Output folder (tables, verdict, candidate/)")->capture_default_str();
  cmd->add_option("--cache", a.cache, "Store of ground truth and finished rows (default: OUTPUT/cache)");
  cmd->add_option("--resolution", a.resolution, "Override every scene's WIDTH HEIGHT")->expected(2);
  cmd->add_option("--filter", a.filter, "Only rows matching KEY=GLOB (KEY: scene, effect, setting; repeatable)");
}

}  // namespace

void addGateVerbs(CLI::App& app, VerbRun& run, const GlobalOptions& global) {
  auto g = std::make_shared<GateArgs>();
  auto* gate = app.add_subcommand(
      "gate", "Judge the shaders (--shaders DIR) against a baseline and tolerances: exit 0 pass, 1 regression, "
              "2 bad input; junit.xml, summary.md, verdict.json and heatmaps in the output folder (docs/gate.md)");
  addCommonOptions(gate, *g, true);
  gate->add_option("--tolerances", g->tolerances, "Tolerances JSON (default: built in; sweeps/gate.tolerances.json)");
  gate->add_flag("--gate-time", g->gateTime, "Also fail on device-time growth (median of the timing repeats)");
  gate->add_flag("--no-report", g->noReport, "Skip the HTML report (OUTPUT/report/index.html)");
  gate->callback([&run, &global, g] { run = [&global, g] { return runGate(*g, global); }; });

  auto* baseline = app.add_subcommand("baseline", "Create, update or approve a gate's baseline");
  baseline->require_subcommand(1);
  auto c = std::make_shared<GateArgs>();
  auto* create = baseline->add_subcommand("create", "Run SPEC with the current shaders and keep every row and output");
  addCommonOptions(create, *c, true);
  create->callback([&run, &global, c] { run = [&global, c] { return runBaselineMake(*c, global, false); }; });
  auto u = std::make_shared<GateArgs>();
  auto* update = baseline->add_subcommand("update", "Re-run the rows (all, or --filter) with the current shaders");
  addCommonOptions(update, *u, true);
  update->callback([&run, &global, u] { run = [&global, u] { return runBaselineMake(*u, global, true); }; });
  auto p = std::make_shared<GateArgs>();
  auto* approve = baseline->add_subcommand("approve", "Take a gate run's candidate rows (all, or --filter) into the baseline");
  approve->add_option("gate_output", p->gateDir, "The gate's output folder")->required();
  approve->add_option("-b,--baseline", p->baseline, "Baseline folder")->required();
  approve->add_option("--filter", p->filter, "Only rows matching KEY=GLOB");
  approve->callback([&run, &global, p] { run = [&global, p] { return runBaselineApprove(*p, global); }; });
}

}  // namespace fxt::app
