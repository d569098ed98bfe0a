// The per-pixel shutter average of motion-blur ground truth, C = (1/e) Int L(t) dt over the
// open shutter: times from the chosen sampler (Owen-scrambled Sobol dimension 0 is stratified
// in time), replicates of independent scrambles for an honest standard error, and adaptive
// doubling of the sample count until the standard error reaches the target (as ao_estimator.h).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "core/error.h"
#include "core/math.h"
#include "core/sampling.h"
#include "groundtruth/mb_settings.h"

namespace fxt {

struct MbEstimate {
  dvec3 color{0.0};   // linear RGB, the shutter average
  dvec3 stderr{0.0};  // per channel: standard error of `color`, >= sqrt(.5)/samples
  int samples = 0;    // shutter times

  // What the adaptive stop and the `mb.stderr` channel use: the worst channel.
  [[nodiscard]] double maxStderr() const { return std::max({stderr.r, stderr.g, stderr.b}); }
};

// `radiance(fractions, colors)` fills, for each shutter fraction u in [0, 1) (frame time
// t = open + e * u), the shaded color the pixel sees at t. It gets a whole round of times at
// once (every replicate's new samples), so a ray tracer may trace them together.
template <typename Radiance>
MbEstimate estimateShutterAverage(const MbSettings& s, std::uint32_t pixelSeed, Radiance&& radiance) {
  const auto replicates = static_cast<std::size_t>(s.replicates);
  std::vector<dvec3> sums(replicates, dvec3(0.0));
  std::vector<double> fractions;
  std::vector<dvec3> colors;
  MbEstimate e;

  const int perReplicateMax = std::max(1, s.maxSamples / s.replicates);
  int done = 0;
  int target = std::min(perReplicateMax, (s.minSamples + s.replicates - 1) / s.replicates);
  while (true) {
    // One round: samples [done, target) of every replicate, replicate-major. Owen-Sobol's
    // first 2^k points of a replicate fall one in each 1/2^k of the shutter; doubling keeps that.
    const auto perReplicate = static_cast<std::size_t>(target - done);
    fractions.clear();
    for (std::size_t k = 0; k < replicates; ++k) {
      const std::uint32_t seed = hashCombine(pixelSeed, static_cast<std::uint32_t>(k));
      const OwenSobolSequence sobol(seed);
      const RandomSequence random(seed);
      for (int i = done; i < target; ++i) {
        const auto index = static_cast<std::uint32_t>(i);
        fractions.push_back(s.sampler == AoSampler::OwenSobol ? sobol.sample(index, 0)
                                                               : random.sample(index, 0));
      }
    }
    colors.assign(fractions.size(), dvec3(0.0));
    radiance(std::span<const double>(fractions), std::span<dvec3>(colors));
    for (std::size_t k = 0; k < replicates; ++k) {
      for (std::size_t i = 0; i < perReplicate; ++i) sums[k] += colors[k * perReplicate + i];
    }
    done = target;
    // As for AO: replicates that all saw the same color (nothing crossed the pixel in any
    // sample) have zero spread, yet a thin object crossing in 1% of the shutter is missed by
    // a few dozen samples. The error is never claimed below the Jeffreys-posterior spread of
    // an event not seen in n trials, sqrt(0.5) / n, in units of a unit color step.
    // Unlike AO's floor, it is added in quadrature, not as a maximum: stratified in time, a
    // moving edge leaves one stratum per replicate random, so the replicate means take two
    // values and a near-agreement (1 of 16 different) under-reports the spread just as a full
    // agreement does, and adaptive stopping picks exactly those. Measured on a sliding tilted
    // edge (MbIntegrator.StandardErrorIsHonest): within 2 sigma 0.915 -> 0.934 (t15: 0.936),
    // rms stderr / rms error 0.89 -> 0.97.
    const double resolution = std::sqrt(0.5) / (static_cast<double>(done) * s.replicates);
    // Replicate means are independent, identically distributed estimates of C.
    dvec3 mean(0.0);
    for (std::size_t k = 0; k < replicates; ++k) mean += sums[k] / static_cast<double>(done);
    mean /= static_cast<double>(replicates);
    dvec3 var(0.0);
    for (std::size_t k = 0; k < replicates; ++k) {
      const dvec3 dm = sums[k] / static_cast<double>(done) - mean;
      var += dm * dm;
    }
    var /= static_cast<double>(replicates - 1);
    e.color = mean;
    e.stderr = glm::sqrt(var / static_cast<double>(replicates) + resolution * resolution);
    if ((s.targetStderr > 0.0 && e.maxStderr() <= s.targetStderr) || done >= perReplicateMax) break;
    target = std::min(perReplicateMax, 2 * done);
  }
  FXT_CHECK_MSG(std::isfinite(e.color.r) && std::isfinite(e.color.g) && std::isfinite(e.color.b),
                "non-finite shutter average ({}, {}, {})", e.color.r, e.color.g, e.color.b);
  e.samples = done * s.replicates;
  return e;
}

}  // namespace fxt
