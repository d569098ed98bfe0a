// The per-point AO estimator shared by the ray-traced truth and the height-field reference:
// directions from the chosen sampler around the normal, one hit distance per direction (to
// the largest radius, so every smaller radius is answered from the same rays), replicates of
// independent scrambles for an honest standard error, and adaptive doubling of the sample
// count until the standard error reaches the target.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "core/math.h"
#include "core/sampling.h"
#include "groundtruth/ao_settings.h"

namespace fxt {

struct AoEstimate {
  std::vector<double> visibility;  // per radius, in [0, 1]
  std::vector<double> stderr;      // per radius: standard error of `visibility`, >= sqrt(.5)/samples
  int samples = 0;                 // directions per radius (all radii share them)
};

// The contribution of one direction whose first hit is at distance d (+inf: none) to V_r.
inline double aoContribution(AoWeighting weighting, double d, double r) {
  if (weighting == AoWeighting::Obscurance) return 1.0 - std::max(1.0 - d / r, 0.0);
  return d >= r ? 1.0 : 0.0;
}

// `hitDistances(directions, maxDistance, distances)` fills, for each unit direction, the
// distance of the first hit, or +inf if there is none within maxDistance. It gets a whole
// round of directions at once, so a ray tracer can trace them as packets. `basis` has the
// normal as z.
template <typename HitDistances>
AoEstimate estimateAo(const AoSettings& s, std::uint32_t pointSeed, const glm::dmat3& basis,
                      HitDistances&& hitDistances) {
  const auto radii = s.radii.size();
  const auto replicates = static_cast<std::size_t>(s.replicates);
  const double rmax = *std::max_element(s.radii.begin(), s.radii.end());
  const bool cosine = s.weighting != AoWeighting::Uniform;
  std::vector<double> sums(replicates * radii, 0.0);
  std::vector<dvec3> directions;
  std::vector<double> distances;
  AoEstimate e;
  e.visibility.assign(radii, 0.0);
  e.stderr.assign(radii, 0.0);

  const int perReplicateMax = std::max(1, s.maxSamples / s.replicates);
  int done = 0;
  int target = std::min(perReplicateMax, (s.minSamples + s.replicates - 1) / s.replicates);
  while (true) {
    // One round: samples [done, target) of every replicate, replicate-major.
    const auto perReplicate = static_cast<std::size_t>(target - done);
    directions.clear();
    for (std::size_t k = 0; k < replicates; ++k) {
      const std::uint32_t seed = hashCombine(pointSeed, static_cast<std::uint32_t>(k));
      const OwenSobolSequence sobol(seed);
      const RandomSequence random(seed);
      for (int i = done; i < target; ++i) {
        const auto index = static_cast<std::uint32_t>(i);
        const dvec2 u = s.sampler == AoSampler::OwenSobol ? sobol.sample2(index) : random.sample2(index);
        directions.push_back(basis * (cosine ? cosineHemisphere(u) : uniformHemisphere(u)));
      }
    }
    distances.assign(directions.size(), 0.0);
    hitDistances(std::span<const dvec3>(directions), rmax, std::span<double>(distances));
    for (std::size_t k = 0; k < replicates; ++k) {
      for (std::size_t i = 0; i < perReplicate; ++i) {
        const double d = distances[k * perReplicate + i];
        for (std::size_t j = 0; j < radii; ++j) {
          sums[k * radii + j] += aoContribution(s.weighting, d, s.radii[j]);
        }
      }
    }
    done = target;
    // Replicates that all saw the same thing (no hit anywhere) have zero spread, yet a 0.2%
    // occluded cone is missed by 64 samples most of the time. The error is never claimed
    // below the Jeffreys-posterior spread of an event not seen in n trials, sqrt(0.5) / n.
    const double resolution = std::sqrt(0.5) / (static_cast<double>(done) * s.replicates);
    double worst = 0.0;
    for (std::size_t j = 0; j < radii; ++j) {
      // Replicate means are independent, identically distributed estimates of V.
      double mean = 0.0;
      for (std::size_t k = 0; k < replicates; ++k) mean += sums[k * radii + j] / done;
      mean /= static_cast<double>(replicates);
      double var = 0.0;
      for (std::size_t k = 0; k < replicates; ++k) {
        const double dm = sums[k * radii + j] / done - mean;
        var += dm * dm;
      }
      var /= static_cast<double>(replicates - 1);
      e.visibility[j] = std::clamp(mean, 0.0, 1.0);
      e.stderr[j] = std::max(std::sqrt(var / static_cast<double>(replicates)), resolution);
      worst = std::max(worst, e.stderr[j]);
    }
    if ((s.targetStderr > 0.0 && worst <= s.targetStderr) || done >= perReplicateMax) break;
    target = std::min(perReplicateMax, 2 * done);
  }
  e.samples = done * s.replicates;
  return e;
}

}  // namespace fxt
