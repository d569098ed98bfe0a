// fxtruth: ray-traced ground truth for screen-space ambient occlusion and motion blur.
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
  fxt::app::GlobalOptions global;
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

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  spdlog::set_pattern("%^%l%$: %v");
  spdlog::set_level(global.verbose ? spdlog::level::debug : spdlog::level::info);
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
