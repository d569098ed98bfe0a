// What each job of a sweep plan costs, estimated before anything runs: ground truth in rays
// (pixels x a bound on the samples per pixel the stopping rule takes), rows from their pixels
// (metrics) and tap-pixels (pixels x taps x runs). The partition (shard_plan.h) prices them at
// fixed reference rates, a pure function of the plan, the same on every host; --dry-run prices
// the truths at rates measured now on this host by a short calibration trace.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "groundtruth/embree_device.h"
#include "pipeline/sweep_plan.h"

namespace fxt {

// Samples per pixel a truth is estimated to take: a target stderr s needs at most
// var/s^2 samples with var <= 1/4 (V and each color channel lie in [0, 1]), clamped to the
// budget [minSamples, maxSamples]; target 0 runs to maxSamples. An upper bound: sky and
// unoccluded pixels stop at the first round and stratified samplers converge faster.
[[nodiscard]] std::int64_t estimatedSamplesPerPixel(int minSamples, int maxSamples, double targetStderr);

// Rays of one truth job: one primary ray per pixel plus one ray per sample (AO: one trace
// serves every radius; the height-field reference traces none). A motion-blur truth that is
// the sharp frame costs its primary rays only.
[[nodiscard]] std::int64_t aoTruthRays(const SweepPlan& plan, const AoTruthJob& job);
[[nodiscard]] std::int64_t mbTruthRays(const SweepPlan& plan, const MbTruthJob& job);

// Shader work of one row: pixels x taps x (timed repeats + the run whose output is compared).
[[nodiscard]] std::int64_t rowPixels(const SweepPlan& plan, const RowJob& row);
[[nodiscard]] std::int64_t rowTapPixels(const SweepPlan& plan, const RowJob& row);

// Reference rates: what the partition balances, in microseconds at these rates. Measured on
// this project's machine (lscpu "Intel(R) Xeon(R) Processor", 2 cores, Mesa lavapipe:
// docs/scale-out.md, bench/shard_wall_time.sh) and fixed, not measured per host, so every host
// computes the same partition; only their ratios matter to the balance.
inline constexpr double kReferenceAoRaysPerSecond = 20e6;
inline constexpr double kReferenceMbRaysPerSecond = 2e6;
inline constexpr double kReferenceRowSeconds = 0.5;               // per row: pipelines, dispatch, readback
inline constexpr double kReferenceMetricSecondsPerPixel = 1e-5;   // per row and pixel: masks, FLIP, SSIM, fits
inline constexpr double kReferenceTapPixelsPerSecond = 1e7;       // lavapipe, the shader's device time

// One row's seconds at the reference rates: its fixed cost, its metrics and its shader work.
[[nodiscard]] double rowSeconds(std::int64_t pixels, std::int64_t tapPixels);

// Microseconds at the reference rates: of a truth's rays, of one row.
[[nodiscard]] std::int64_t truthCostMicros(EffectKind effect, std::int64_t rays);
[[nodiscard]] std::int64_t rowCostMicros(std::int64_t pixels, std::int64_t tapPixels);

// Rates to turn the estimate into seconds on this host.
struct CostRates {
  double aoRaysPerSecond = kReferenceAoRaysPerSecond;
  double mbRaysPerSecond = kReferenceMbRaysPerSecond;
  // The share of the model's samples bound (estimatedSamplesPerPixel) the stopping rule took
  // in the calibration trace: sky, open and still pixels stop early.
  double aoShareOfBound = 1.0;
  double mbShareOfBound = 1.0;
  std::string source = "the reference rates";  // how they were had, for the printout
};

// Traces each effect's first truth job of the plan at a small resolution (at most 64 pixels
// wide, the job's own settings with at most 256 samples per pixel, no cache): its rays over its
// seconds, and its rays over the model's bound for that trace. An effect without a job keeps
// the reference rate. Rows keep the reference rates (pricing them here would need a shader run).
CostRates measureCostRates(const SweepPlan& plan, EmbreeDevice& embree);

// Seconds of a truth of `effect` with `rays` (the model's bound) at `rates`.
[[nodiscard]] double truthSeconds(EffectKind effect, std::int64_t rays, const CostRates& rates);

}  // namespace fxt
