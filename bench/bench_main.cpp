// Benchmark entry point: records the CPU model and thread count in the report's context so
// every number carries the machine it was measured on.
#include <benchmark/benchmark.h>
#include <tbb/info.h>

#include <fstream>
#include <string>
#include <thread>

#include "core/progress.h"

namespace {
std::string cpuModel() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  }
  return "unknown";
}
}  // namespace

int main(int argc, char** argv) {
  fxt::Progress::setQuiet(true);
  benchmark::AddCustomContext("cpu_model", cpuModel());
  benchmark::AddCustomContext("threads", std::to_string(tbb::info::default_concurrency()));
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
