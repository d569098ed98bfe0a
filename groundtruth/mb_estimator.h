// The per-pixel shutter average of motion-blur ground truth, C = (1/e) Int L(t) dt over the
// open shutter: times from the chosen sampler (Owen-scrambled Sobol dimension 0 is stratified
// in time), replicates of independent scrambles for the standard error, and adaptive doubling
// of the sample count until the standard error reaches the target, by the cross-fitted rule
// of stopping_rule.h (as ao_estimator.h; docs/ground-truth-statistics.md).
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
#include "groundtruth/stopping_rule.h"

namespace fxt {

struct MbEstimate {
  dvec3 color{0.0};   // linear RGB, the shutter average
  dvec3 stderr{0.0};  // per channel: standard error of `color`, >= the resolution floor
  int samples = 0;    // shutter times

  // What the adaptive stop and the `mb.stderr` channel use: the worst channel.
  [[nodiscard]] double maxStderr() const { return std::max({stderr.r, stderr.g, stderr.b}); }
};

// The shutter fractions of one round: samples [done, target) of each sequence of `seeds`,
// sequence-major, from the 16-lane batches of core/sampling.h: the scalar sequences' values
// (OwenSobolSequence / RandomSequence dimension 0), bit for bit.
inline void roundFractions(AoSampler sampler, std::span<const std::uint32_t> seeds, int done, int target,
                           std::vector<double>& out) {
  constexpr double kToUnit = 0x1p-32;
  const bool sobol = sampler == AoSampler::OwenSobol;
  const int round = target - done;
  SampleBits bits;
  out.clear();
  if (round < kSampleLanes) {  // several sequences to a batch (under 16 * 256 lanes in all)
    const int sequences = static_cast<int>(seeds.size());
    const int total = sequences * round;
    const auto d = static_cast<std::uint32_t>(done);
    for (int first = 0; first < total; first += kSampleLanes) {
      if (sobol) {
        owenSobol2(seeds.data(), sequences, first, round, d, bits);
      } else {
        random2(seeds.data(), sequences, first, round, d, bits);
      }
      for (int l = 0; l < std::min(kSampleLanes, total - first); ++l) out.push_back(bits.u[0][l] * kToUnit);
    }
    return;
  }
  for (const std::uint32_t seed : seeds) {
    for (int i = done; i < target; i += kSampleLanes) {
      const auto first = static_cast<std::uint32_t>(i);
      if (sobol) {
        owenSobol2(seed, first, bits);
      } else {
        random2(seed, first, bits);
      }
      for (int l = 0; l < std::min(kSampleLanes, target - i); ++l) out.push_back(bits.u[0][l] * kToUnit);
    }
  }
}

// `radiance(fractions, colors)` fills, for each shutter fraction u in [0, 1) (frame time
// t = open + e * u), the shaded color the pixel sees at t. It gets a whole round of times at
// once (every replicate's new samples), so a ray tracer may trace them together.
template <typename Radiance>
MbEstimate estimateShutterAverage(const MbSettings& s, std::uint32_t pixelSeed, Radiance&& radiance) {
  const auto replicates = static_cast<std::size_t>(s.replicates);
  std::vector<double> sums(replicates * 3, 0.0);
  std::vector<std::uint32_t> seeds(replicates);
  for (std::size_t k = 0; k < replicates; ++k) seeds[k] = hashCombine(pixelSeed, static_cast<std::uint32_t>(k));
  std::vector<double> fractions;
  std::vector<dvec3> colors;
  CrossFitStopping stopping(s.replicates, 3, s.targetStderr);
  stopping.start();
  const auto half = static_cast<std::size_t>(stopping.half());
  // Each half's lowest and highest value seen per channel: the contrast its floor scales by.
  dvec3 low[2] = {dvec3(kInfinity), dvec3(kInfinity)}, high[2] = {dvec3(-kInfinity), dvec3(-kInfinity)};
  std::vector<double> range(6);
  MbEstimate e;

  const int perReplicateMax = std::max(1, s.maxSamples / s.replicates);
  int done = 0;
  int target = CrossFitStopping::firstRound(s.replicates, s.minSamples, s.maxSamples, s.targetStderr);
  while (true) {
    // One round: samples [done, target) of every replicate, replicate-major. Owen-Sobol's
    // first 2^k points of a replicate fall one in each 1/2^k of the shutter, its first
    // 3 2^k three in each; doubling keeps that.
    const auto perReplicate = static_cast<std::size_t>(target - done);
    roundFractions(s.sampler, seeds, done, target, fractions);
    colors.assign(fractions.size(), dvec3(0.0));
    radiance(std::span<const double>(fractions), std::span<dvec3>(colors));
    for (std::size_t k = 0; k < replicates; ++k) {
      const int h = k < half ? 0 : 1;
      for (std::size_t i = 0; i < perReplicate; ++i) {
        const dvec3& c = colors[k * perReplicate + i];
        for (int ch = 0; ch < 3; ++ch) sums[k * 3 + static_cast<std::size_t>(ch)] += c[ch];
        low[h] = glm::min(low[h], c);
        high[h] = glm::max(high[h], c);
      }
    }
    done = target;
    // The resolution floor per channel (stopping_rule.h) scaled by the contrast the half saw
    // in it: a channel that stays constant across an edge (both surfaces alike in it) has no
    // step to resolve. Times stratified across one edge leave each replicate one random
    // stratum: its mean is one of two lattice values, a Bernoulli of unknown f, variance
    // f (1 - f) per step^2. The floor stands in where a half's replicates agree, and then f's
    // Jeffreys posterior given n agreeing draws has E[f (1 - f)] = (n + 1/2) / (2 (n + 1) (n + 2)),
    // not the 1/6 of an f nothing is known about: sqrt(6 that) of the floor (0.53 for n = 8).
    // A half that saw one color only (nothing crossed the pixel in its samples) knows neither
    // the contrast nor f of what it missed: the unit step (colors' usual range), and the full
    // floor, as for AO.
    for (int h = 0; h < 2; ++h) {
      const dvec3 contrast = high[h] - low[h];
      const bool sawOneColor = contrast.r == 0.0 && contrast.g == 0.0 && contrast.b == 0.0;
      const double n = h == 0 ? static_cast<double>(half) : static_cast<double>(replicates - half);
      const double agreeing = std::sqrt(6.0 * (n + 0.5) / (2.0 * (n + 1.0) * (n + 2.0)));
      for (int ch = 0; ch < 3; ++ch) {
        range[static_cast<std::size_t>(h * 3 + ch)] = sawOneColor ? 1.0 : agreeing * contrast[ch];
      }
    }
    if (stopping.round(done, sums, range, done >= perReplicateMax)) break;
    target = std::min(perReplicateMax, 2 * done);
  }
  for (int ch = 0; ch < 3; ++ch) {
    e.color[ch] = stopping.value(ch);
    e.stderr[ch] = stopping.stderr(ch);
  }
  FXT_CHECK_MSG(std::isfinite(e.color.r) && std::isfinite(e.color.g) && std::isfinite(e.color.b),
                "non-finite shutter average ({}, {}, {})", e.color.r, e.color.g, e.color.b);
  e.samples = done * s.replicates;
  return e;
}

}  // namespace fxt
