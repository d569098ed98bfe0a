// fxtruth: ray-traced ground truth for screen-space ambient occlusion and motion blur.
// Exit codes, the same for every verb: 0 success (a gate: pass), 1 a gate's regression,
// 2 bad input (parse errors included), 3 internal error.
#include <spdlog/spdlog.h>
#include <tbb/global_control.h>

#include <cstdio>
#include <memory>

#include "app/verbs.h"
#include "core/error.h"
#include "core/progress.h"

int main(int argc, char** argv) {
  CLI::App app{"fxtruth: how wrong are your screen-space effects? Ray-traced ground truth for "
               "ambient occlusion and motion blur."};
  app.set_version_flag("--version", std::string(FXTRUTH_VERSION));
  app.require_subcommand(1);
  // Global options may come before or after the verb (`fxtruth run --shaders DIR`).
  app.fallthrough();
  fxt::app::GlobalOptions global;
  global.commandLine.assign(argv, argv + argc);
  app.add_option("--threads", global.threads, "Worker threads (0: all cores)")
      ->check(CLI::Range(0, 1024));
  app.add_flag("-q,--quiet", global.quiet, "No progress output");
  app.add_flag("-v,--verbose", global.verbose, "Debug logging");
  app.add_option("--device", global.device, "Vulkan device: index or part of its name (default: lavapipe)");
  app.add_option("--shaders", global.shaders, "Shader folder to compile (default: the source's shaders/)");
  app.add_flag("--allow-outside-assets", global.allowOutsideAssets,
               "Let a scene's asset paths (a manifest's glTF, a glTF's buffers and images) resolve "
               "outside the scene's folder");

  fxt::app::VerbRun run;
  fxt::app::addScenesVerb(app, run);
  fxt::app::addGBufferVerb(app, run, global);
  fxt::app::addShadeVerb(app, run, global);
  fxt::app::addTruthVerb(app, run, global);
  fxt::app::addSweepVerbs(app, run, global);
  fxt::app::addGateVerbs(app, run, global);
  fxt::app::addReportVerb(app, run, global);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every other parse error is bad input: exit 2, like any other.
    return app.exit(e) == 0 ? 0 : 2;
  }
  spdlog::set_pattern("%^%l%$: %v");
  spdlog::set_level(global.verbose ? spdlog::level::debug
                   : global.quiet ? spdlog::level::warn
                                  : spdlog::level::info);
  fxt::Progress::setQuiet(global.quiet);
  std::unique_ptr<tbb::global_control> threads;
  if (global.threads > 0) {
    threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                    static_cast<std::size_t>(global.threads));
  }
  try {
    return run();
  } catch (const fxt::Error& e) {
    std::fprintf(stderr, "fxtruth: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fxtruth: internal error (please report): %s\n", e.what());
    return 3;
  }
}
