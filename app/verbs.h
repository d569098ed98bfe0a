// The fxtruth command line: each verb registers its options on the CLI11 app and returns the
// function that runs it. Verbs only wire modules together; the work lives in the libraries.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

#include "scenes/asset_path.h"

namespace fxt::app {

using VerbRun = std::function<int()>;

// Options every verb shares (threads, quiet), applied before a verb runs.
struct GlobalOptions {
  int threads = 0;  // 0: all cores
  bool quiet = false;
  bool verbose = false;
  std::string device;   // Vulkan device for the shaders: "" (lavapipe), an index, or part of a name
  std::string shaders;  // shader folder to compile from; "" : the source tree's shaders/
  std::vector<std::string> commandLine;  // argv, recorded with results
  bool allowOutsideAssets = false;  // scene assets may resolve outside the scene's folder
};

// What the loaders need from the global options.
inline SceneLoadOptions sceneLoadOptions(const GlobalOptions& global) {
  return {global.allowOutsideAssets};
}

void addScenesVerb(CLI::App& app, VerbRun& run);
void addGBufferVerb(CLI::App& app, VerbRun& run, const GlobalOptions& global);
void addShadeVerb(CLI::App& app, VerbRun& run, const GlobalOptions& global);
// `shade ao`, registered by addShadeVerb on its `shade` subcommand (app/verb_shade_ao.cpp).
void addShadeAoCommand(CLI::App& shade, VerbRun& run, const GlobalOptions& global);
void addTruthVerb(CLI::App& app, VerbRun& run, const GlobalOptions& global);
void addSweepVerbs(CLI::App& app, VerbRun& run, const GlobalOptions& global);
// `gate` and `baseline create|update|approve` (app/verb_gate.cpp).
void addGateVerbs(CLI::App& app, VerbRun& run, const GlobalOptions& global);
// `report DIR` (app/verb_report.cpp).
void addReportVerb(CLI::App& app, VerbRun& run, const GlobalOptions& global);
// `truth mb`, registered by addTruthVerb on its `truth` subcommand.
void addTruthMbCommand(CLI::App& truth, VerbRun& run, const GlobalOptions& global);

}  // namespace fxt::app
