#include "pipeline/cost_model.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "groundtruth/ao_truth.h"
#include "groundtruth/mb_truth.h"
#include "groundtruth/ray_scene.h"

namespace fxt {

namespace {

std::int64_t pixels(const SweepPlan& plan, std::size_t scene) {
  const ivec2 r = plan.scenes[scene].scene.resolution;
  return static_cast<std::int64_t>(r.x) * r.y;
}

// The scene at a calibration resolution: at most 64 pixels wide, its aspect kept.
Scene calibrationScene(Scene scene) {
  const int w = std::min(64, scene.resolution.x);
  const int h = std::max(1, static_cast<int>(std::lround(static_cast<double>(w) * scene.resolution.y / scene.resolution.x)));
  scene.resolution = {w, h};
  return scene;
}

double rate(std::uint64_t rays, double seconds) { return seconds > 0.0 ? static_cast<double>(rays) / seconds : 0.0; }

}  // namespace

std::int64_t estimatedSamplesPerPixel(int minSamples, int maxSamples, double targetStderr) {
  if (targetStderr <= 0.0) return maxSamples;
  const double bound = std::ceil(0.25 / (targetStderr * targetStderr));
  const double clamped = std::clamp(bound, static_cast<double>(std::min(minSamples, maxSamples)),
                                    static_cast<double>(maxSamples));
  return static_cast<std::int64_t>(clamped);
}

std::int64_t aoTruthRays(const SweepPlan& plan, const AoTruthJob& job) {
  const AoSettings& s = job.settings;
  return pixels(plan, job.scene) * (1 + estimatedSamplesPerPixel(s.minSamples, s.maxSamples, s.targetStderr));
}

std::int64_t mbTruthRays(const SweepPlan& plan, const MbTruthJob& job) {
  if (job.sharpFrame) return pixels(plan, job.scene);
  const MbSettings& s = job.settings;
  return pixels(plan, job.scene) * (1 + estimatedSamplesPerPixel(s.minSamples, s.maxSamples, s.targetStderr));
}

std::int64_t rowPixels(const SweepPlan& plan, const RowJob& row) { return pixels(plan, row.scene); }

std::int64_t rowTapPixels(const SweepPlan& plan, const RowJob& row) {
  const int taps = row.ao ? row.ao->taps : row.motionBlur ? row.motionBlur->taps : 1;
  return pixels(plan, row.scene) * taps * (plan.timingRepeats + 1);
}

std::int64_t truthCostMicros(EffectKind effect, std::int64_t rays) {
  const double rate = effect == EffectKind::Ao ? kReferenceAoRaysPerSecond : kReferenceMbRaysPerSecond;
  return static_cast<std::int64_t>(std::llround(static_cast<double>(rays) / rate * 1e6));
}

double rowSeconds(std::int64_t pixels, std::int64_t tapPixels) {
  return kReferenceRowSeconds + static_cast<double>(pixels) * kReferenceMetricSecondsPerPixel +
         static_cast<double>(tapPixels) / kReferenceTapPixelsPerSecond;
}

std::int64_t rowCostMicros(std::int64_t pixels, std::int64_t tapPixels) {
  return static_cast<std::int64_t>(std::llround(rowSeconds(pixels, tapPixels) * 1e6));
}

namespace {

struct Calibration {
  std::uint64_t rays = 0;
  double seconds = 0.0;
  std::int64_t bound = 0;  // the model's rays for the same trace
};

std::string describe(const char* effect, const Calibration& c, const std::string& scene, ivec2 resolution) {
  return fmt::format("{} {:.2f} Mrays/s and {:.0f}% of the samples bound ({} rays of {} at {}x{} in {:.0f} ms)", effect,
                     rate(c.rays, c.seconds) / 1e6, 100.0 * static_cast<double>(c.rays) / static_cast<double>(c.bound),
                     c.rays, scene, resolution.x, resolution.y, c.seconds * 1e3);
}

template <typename Settings>
Settings capped(Settings s) {
  s.maxSamples = std::min(s.maxSamples, 256);
  s.minSamples = std::min(s.minSamples, s.maxSamples);
  return s;
}

}  // namespace

CostRates measureCostRates(const SweepPlan& plan, EmbreeDevice& embree) {
  CostRates rates;
  std::vector<std::string> parts;
  for (std::size_t t = 0; t < plan.aoTruths.size(); ++t) {
    const AoTruthJob& job = plan.aoTruths[t];
    if (!truthHasRows(plan, EffectKind::Ao, t)) continue;
    const Scene scene = calibrationScene(plan.scenes[job.scene].scene);
    const RayScene rays(scene, embree);
    const AoSettings s = capped(job.settings);
    const AoTruth truth = computeAoTruth(rays, s, AoReference::RayTraced, nullptr);
    const Calibration c{truth.result.stats.rays, truth.result.stats.seconds,
                        static_cast<std::int64_t>(scene.resolution.x) * scene.resolution.y *
                            (1 + estimatedSamplesPerPixel(s.minSamples, s.maxSamples, s.targetStderr))};
    if (c.seconds > 0.0 && c.rays > 0) {
      rates.aoRaysPerSecond = rate(c.rays, c.seconds);
      rates.aoShareOfBound = static_cast<double>(c.rays) / static_cast<double>(c.bound);
      parts.push_back(describe("AO", c, plan.scenes[job.scene].id, scene.resolution));
    }
    break;
  }
  for (std::size_t t = 0; t < plan.mbTruths.size(); ++t) {
    const MbTruthJob& job = plan.mbTruths[t];
    if (job.sharpFrame || !truthHasRows(plan, EffectKind::MotionBlur, t)) continue;
    const Scene scene = calibrationScene(plan.scenes[job.scene].scene);
    const RayScene rays(scene, embree);
    const MbSettings s = capped(job.settings);
    const MbTruth truth = computeMbTruth(rays, s, nullptr);
    const Calibration c{truth.stats.rays, truth.stats.seconds,
                        static_cast<std::int64_t>(scene.resolution.x) * scene.resolution.y *
                            (1 + estimatedSamplesPerPixel(s.minSamples, s.maxSamples, s.targetStderr))};
    if (c.seconds > 0.0 && c.rays > 0) {
      rates.mbRaysPerSecond = rate(c.rays, c.seconds);
      rates.mbShareOfBound = static_cast<double>(c.rays) / static_cast<double>(c.bound);
      parts.push_back(describe("motion blur", c, plan.scenes[job.scene].id, scene.resolution));
    }
    break;
  }
  rates.source = parts.empty() ? "the reference rates (nothing to calibrate)"
                               : fmt::format("rates measured now on this host: {}",
                                             fmt::join(parts, "; "));
  return rates;
}

double truthSeconds(EffectKind effect, std::int64_t rays, const CostRates& rates) {
  const bool ao = effect == EffectKind::Ao;
  const double rate = ao ? rates.aoRaysPerSecond : rates.mbRaysPerSecond;
  const double share = ao ? rates.aoShareOfBound : rates.mbShareOfBound;
  return static_cast<double>(rays) * share / rate;
}

}  // namespace fxt
