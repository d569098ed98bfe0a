// What a run leaves in its output folder (docs/results.md is the dictionary of every column):
// results.csv (wide, one row per scene x effect x setting), results_ao.csv and
// results_motion_blur.csv (the same per effect, every cell filled), results_long.csv (tidy: one
// row per scene x effect x setting x mask x metric, with interval and unit), results.json (the
// run and its rows), run.json (spec, command line, versions, device, CPU, start and end),
// pareto.csv and summary.md.
#pragma once

#include <chrono>
#include <nlohmann/json.hpp>

#include "pipeline/result_table.h"
#include "pipeline/sweep_runner.h"

namespace fxt {

struct RunRecord {
  const SweepSpec* spec = nullptr;
  const RunOptions* options = nullptr;
  const SweepPlan* plan = nullptr;
  Versions versions;
  std::chrono::system_clock::time_point started;
  std::chrono::system_clock::time_point finished;
};

// Accuracy vs time: the rows on the front of all.rmse vs ms within each scene, effect and truth
// (an AO radius or a truth budget is a different truth: fronts never mix them).
ResultTable paretoTable(const ResultTable& rows);

// The tidy table of `rows`: every comparison metric and cost as its own row.
ResultTable longTable(const ResultTable& rows);

nlohmann::json runJson(const RunRecord& record, const SweepOutcome& outcome);

void writeSweepOutputs(const RunRecord& record, const SweepOutcome& outcome);

// "2026-12-15T07:40:40Z".
std::string isoUtc(std::chrono::system_clock::time_point t);

// "Intel(R) Xeon(R) ..." from /proc/cpuinfo ("unknown" when it cannot be read).
std::string cpuModelName();

}  // namespace fxt
