// `fxtruth sweep SPEC` and `fxtruth run`: a plan of ground truth, shader runs and comparisons,
// reusing the store; tidy tables, Pareto fronts and a summary under the output folder.
#include <fmt/format.h>

#include <algorithm>
#include <memory>
#include <optional>

#include "app/report_line.h"
#include "app/resolution_option.h"
#include "app/verbs.h"
#include "core/error.h"
#include "pipeline/sweep_runner.h"

namespace fxt::app {

namespace {

struct SweepArgs {
  std::string spec;  // empty: the built-in run
  std::string output = "out";
  std::string cache;  // empty: OUTPUT/cache
  std::vector<int> resolution;
  bool dryRun = false;
  bool noImages = false;
  bool noReport = false;
  std::vector<std::string> filter;
};

int runSweepVerb(const SweepArgs& a, const GlobalOptions& global) {
  SweepSpec spec = a.spec.empty() ? defaultRunSpec() : loadSweepSpec(a.spec);
  if (const auto r = resolutionFrom(a.resolution)) spec.resolution = *r;
  RunOptions options;
  options.output = a.output;
  options.cache = a.cache.empty() ? options.output / "cache" : std::filesystem::path(a.cache);
  options.device = global.device;
  options.shaders = global.shaders;
  options.images = !a.noImages;
  options.commandLine = global.commandLine;
  options.filter = parsePlanFilter(a.filter);
  options.scenes = sceneLoadOptions(global);
  if (a.dryRun) {
    fmt::print("plan of '{}' (cache {}):\n", spec.name, options.cache.string());
    const auto steps = planSweep(spec, options);
    for (const auto& step : steps) fmt::print("  {:<14} {:<44} {}\n", step.scene, step.job, step.status);
    const auto rows = std::count_if(steps.begin(), steps.end(),
                                    [](const PlanStep& s) { return s.job.rfind("shade+compare", 0) == 0; });
    if (rows == 0) throw makeError("sweep '{}': the plan has no rows", spec.name);
    return 0;
  }
  const SweepOutcome outcome = runSweep(spec, options);
  std::optional<report::ReportSummary> written;
  if (!a.noReport) written = report::writeReport(options.output, {{}, options.cache});
  if (global.quiet) return 0;
  fmt::print("{}", formatSummaryTable(outcome.rows));
  fmt::print("\n{} rows ({} computed, {} reused); ground truth {} computed, {} from the cache; "
             "{:.1f} s (ground truth {:.1f} s, shaders {:.1f} s, metrics {:.1f} s)\n",
             outcome.rows.rows().size(), outcome.rowsComputed, outcome.rowsReused,
             outcome.truthComputed, outcome.truthReused, outcome.totalSeconds,
             outcome.groundTruthSeconds, outcome.shaderSeconds, outcome.metricSeconds);
  fmt::print("-> {}/: results.csv (wide), results_long.csv (tidy), results_ao.csv, "
             "results_motion_blur.csv, results.json, run.json, pareto.csv, summary.md\n",
             options.output.string());
  if (written) printReportWritten(*written);
  return 0;
}

void addOptions(CLI::App* cmd, SweepArgs& a) {
  cmd->add_option("-o,--output", a.output, "Output folder")->capture_default_str();
  cmd->add_option("--cache", a.cache, "Store of ground truth and finished rows (default: OUTPUT/cache)");
  cmd->add_option("--resolution", a.resolution, "Override every scene's WIDTH HEIGHT")->expected(2);
  cmd->add_flag("--dry-run", a.dryRun, "Print the plan and what the cache holds; run nothing");
  cmd->add_flag("--no-images", a.noImages, "Skip the shader-output and error-map EXRs");
  cmd->add_flag("--no-report", a.noReport, "Skip the HTML report (OUTPUT/report/index.html; `fxtruth report` writes it later)");
  cmd->add_option("--filter", a.filter,
                  "Only rows matching KEY=GLOB (KEY: scene, effect, setting; repeatable: one key's "
                  "globs OR, different keys AND)");
}

}  // namespace

void addSweepVerbs(CLI::App& app, VerbRun& run, const GlobalOptions& global) {
  auto sweep = std::make_shared<SweepArgs>();
  auto* s = app.add_subcommand("sweep", "Run a sweep spec (JSON: scenes x effect settings, docs/sweeps.md)");
  s->add_option("spec", sweep->spec, "The sweep spec file")->required()->check(CLI::ExistingFile);
  addOptions(s, *sweep);
  s->callback([&run, &global, sweep] { run = [&global, sweep] { return runSweepVerb(*sweep, global); }; });

  auto main = std::make_shared<SweepArgs>();
  auto* r = app.add_subcommand(
      "run", "The main job: every built-in scene, each effect it asks for, both seed tiers and a "
             "small sweep; a table on screen, tables, images and summary.md in the output folder");
  addOptions(r, *main);
  r->callback([&run, &global, main] { run = [&global, main] { return runSweepVerb(*main, global); }; });
}

}  // namespace fxt::app
