// `fxtruth report DIR`: the HTML report of a finished run, sweep or gate (report/report_writer.h).
#include <fmt/format.h>

#include <memory>

#include "app/report_line.h"
#include "app/verbs.h"

namespace fxt::app {

namespace {

struct ReportArgs {
  std::string folder;
  std::string baseline;
  std::string cache;
};

}  // namespace

void printReportWritten(const report::ReportSummary& summary) {
  fmt::print("-> {}/index.html: report of {} rows ({:.1f} MB, {:.2f} s)\n", summary.folder.string(), summary.rows,
             static_cast<double>(summary.bytes) / 1e6, summary.seconds);
}

void addReportVerb(CLI::App& app, VerbRun& run, const GlobalOptions& global) {
  auto args = std::make_shared<ReportArgs>();
  auto* r = app.add_subcommand("report", "Write DIR/report/index.html: the HTML comparison report of the output "
                                         "folder of `run`, `sweep` or `gate` (opens from file://, no server)");
  r->add_option("folder", args->folder, "The output folder (holds results.json)")->required()->check(CLI::ExistingDirectory);
  r->add_option("-b,--baseline", args->baseline, "A gate's baseline folder: show its outputs and the difference")
      ->check(CLI::ExistingDirectory);
  r->add_option("--cache", args->cache, "The run's store (default: the cache its run.json names)");
  r->callback([&run, &global, args] {
    run = [&global, args] {
      const auto summary = report::writeReport(args->folder, {args->baseline, args->cache});
      if (!global.quiet) printReportWritten(summary);
      return 0;
    };
  });
}

}  // namespace fxt::app
