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
#include "groundtruth/embree_device.h"
#include "pipeline/cost_model.h"
#include "pipeline/shard_plan.h"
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
  std::string shard;  // "I/N"
  bool assemble = false;
  bool noReport = false;
  std::vector<std::string> filter;
};

// "42 s", "3.5 min", "2.1 h", "4.3 days": estimates read at a glance.
std::string duration(double seconds) {
  if (seconds < 90.0) return fmt::format("{:.1f} s", seconds);
  if (seconds < 5400.0) return fmt::format("{:.1f} min", seconds / 60.0);
  if (seconds < 172800.0) return fmt::format("{:.1f} h", seconds / 3600.0);
  return fmt::format("{:.1f} days", seconds / 86400.0);
}

// A truth group's estimate on this host: its truth at the measured rates, its rows at the reference.
double groupSeconds(const TruthGroup& group, const CostRates& rates) {
  return truthSeconds(group.effect, group.rays, rates) + static_cast<double>(group.rowMicros) * 1e-6;
}

// The dry-run's cost section: each truth group (a truth and its rows) with its estimate, and
// with --shard the partition of the whole plan over N.
void printCosts(const SweepPlan& plan, const std::optional<ShardSelection>& shard) {
  EmbreeDevice embree;
  const CostRates rates = measureCostRates(plan, embree);
  const ShardPartition partition = partitionPlan(plan, shard ? shard->count : 1);
  fmt::print("cost (estimates: truth rays = pixels x (1 + samples per pixel: the bound for the budget and target "
             "stderr), seconds at {}; rows at the reference: {:.1f} s + {:.0f} us per pixel + tap-pixels (pixels x "
             "taps x (repeats + 1)) at {:.3g}/s):\n",
             rates.source, kReferenceRowSeconds, kReferenceMetricSecondsPerPixel * 1e6, kReferenceTapPixelsPerSecond);
  double totalSeconds = 0.0;
  std::int64_t totalRays = 0;
  for (std::size_t g = 0; g < partition.groups.size(); ++g) {
    const TruthGroup& group = partition.groups[g];
    const double seconds = groupSeconds(group, rates);
    totalSeconds += seconds;
    totalRays += group.rays;
    fmt::print("  {:<52} {:>4} rows  rays {:<9.3g} tap-pixels {:<9.3g} ~{} (truth {}){}\n", group.label,
               group.rows.size(), static_cast<double>(group.rays), static_cast<double>(group.tapPixels),
               duration(seconds), duration(truthSeconds(group.effect, group.rays, rates)),
               shard ? fmt::format("  shard {}", partition.shardOf[g]) : "");
  }
  fmt::print("  total: {} truth groups, {} rows, {:.3g} rays, ~{} in one process on this host\n",
             partition.groups.size(), plan.rows.size(), static_cast<double>(totalRays), duration(totalSeconds));
  if (!shard) return;
  fmt::print("shards ({}: a truth and its rows never split; largest group first to the least-loaded shard, "
             "by cost at the reference rates):\n",
             partition.count);
  for (int i = 0; i < partition.count; ++i) {
    std::size_t groups = 0, rows = 0;
    double seconds = 0.0;
    for (std::size_t g = 0; g < partition.groups.size(); ++g) {
      if (partition.shardOf[g] != i) continue;
      const TruthGroup& group = partition.groups[g];
      ++groups;
      rows += group.rows.size();
      seconds += groupSeconds(group, rates);
    }
    fmt::print("  shard {}/{}: {} truth groups, {} rows, ~{} here ({} at the reference rates){}\n", i,
               partition.count, groups, rows, duration(seconds),
               duration(static_cast<double>(partition.load[static_cast<std::size_t>(i)]) * 1e-6),
               i == shard->index ? "  <- this shard" : "");
  }
  fmt::print("  imbalance {:.2f} (largest shard / mean)\n", partition.imbalance());
  if (const std::string why = partition.coarseness(); !why.empty()) fmt::print("  too coarse to balance: {}\n", why);
}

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
  if (!a.shard.empty()) options.shard = parseShardSelection(a.shard);
  options.assemble = a.assemble;
  if (options.shard && options.assemble) {
    throw makeError("--shard and --assemble: a shard computes its part, --assemble computes nothing; run the "
                    "shards, then one --assemble");
  }
  if (a.dryRun) {
    fmt::print("plan of '{}' (cache {}{}):\n", spec.name, options.cache.string(),
               options.shard ? fmt::format(", shard {}/{}", options.shard->index, options.shard->count) : "");
    SweepPlan whole;
    const auto steps = planSweep(spec, options, &whole);
    for (const auto& step : steps) fmt::print("  {:<14} {:<44} {}\n", step.scene, step.job, step.status);
    if (whole.rows.empty()) throw makeError("sweep '{}': the plan has no rows", spec.name);
    printCosts(whole, options.shard);
    return 0;
  }
  const SweepOutcome outcome = runSweep(spec, options);
  if (options.shard && outcome.rows.rows().empty()) {
    if (!global.quiet) {
      fmt::print("shard {}/{} of '{}': no rows (the plan has fewer truth groups than shards)\n",
                 options.shard->index, options.shard->count, spec.name);
    }
    return 0;
  }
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
  cmd->add_option("--shard", a.shard,
                  "Run only part I of N of the rows (I from 0), balanced by estimated cost; every shard on "
                  "one --cache, then one --assemble (docs/scale-out.md)");
  cmd->add_flag("--assemble", a.assemble,
                "Write the tables from the rows in the store, computing nothing; fails (exit 2) naming "
                "what is missing");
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
