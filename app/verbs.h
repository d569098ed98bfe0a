// The fxtruth command line: each verb registers its options on the CLI11 app and returns the
// function that runs it. Verbs only wire modules together; the work lives in the libraries.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>

namespace fxt::app {

using VerbRun = std::function<int()>;

// Options every verb shares (threads, quiet), applied before a verb runs.
struct GlobalOptions {
  int threads = 0;  // 0: all cores
  bool quiet = false;
  bool verbose = false;
};

void addScenesVerb(CLI::App& app, VerbRun& run);
void addGBufferVerb(CLI::App& app, VerbRun& run);
void addTruthVerb(CLI::App& app, VerbRun& run);

}  // namespace fxt::app
