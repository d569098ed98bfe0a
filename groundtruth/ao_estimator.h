// The per-point AO estimator shared by the ray-traced truth and the height-field reference:
// directions from the chosen sampler around the normal, one hit distance per direction (to
// the largest radius, so every smaller radius is answered from the same rays), replicates of
// independent scrambles for the standard error, and adaptive doubling of the sample count
// until the standard error reaches the target, by the cross-fitted rule of stopping_rule.h
// (derived and measured in docs/ground-truth-statistics.md).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/math.h"
#include "core/sampling.h"
#include "groundtruth/ao_settings.h"
#include "groundtruth/stopping_rule.h"

namespace fxt {

struct AoEstimate {
  std::vector<double> visibility;  // per radius, in [0, 1]
  std::vector<double> stderr;      // per radius: standard error of `visibility`, >= the resolution floor
  int samples = 0;                 // directions per radius (all radii share them)
};

// The contribution of one direction whose first hit is at distance d (+inf: none) to V_r.
inline double aoContribution(AoWeighting weighting, double d, double r) {
  if (weighting == AoWeighting::Obscurance) return 1.0 - std::max(1.0 - d / r, 0.0);
  return d >= r ? 1.0 : 0.0;
}

// One estimator per thread: it keeps its scratch between points, so estimating allocates
// nothing once the first point has sized it.
class AoEstimator {
 public:
  explicit AoEstimator(AoSettings settings)
      : s_(validated(std::move(settings))),
        stopping_(s_.replicates, static_cast<int>(s_.radii.size()), s_.targetStderr) {
    rmax_ = static_cast<float>(*std::max_element(s_.radii.begin(), s_.radii.end()));
    map_ = s_.weighting == AoWeighting::Uniform ? HemisphereMap::Uniform : HemisphereMap::Cosine;
    hardOneRadius_ = s_.radii.size() == 1 && s_.weighting != AoWeighting::Obscurance;
    seeds_.resize(static_cast<std::size_t>(s_.replicates));
    sums_.resize(static_cast<std::size_t>(s_.replicates) * s_.radii.size());
    ranges_.assign(2 * s_.radii.size(), 1.0);  // every contribution is in [0, 1]
  }

  [[nodiscard]] const AoSettings& settings() const { return s_; }
  // The farthest distance that matters (the largest radius): where a tracer may stop.
  [[nodiscard]] float maxDistance() const { return rmax_; }
  // Whether only "hit within the radius or not" matters: one radius, hard cutoff.
  [[nodiscard]] bool occlusionOnly() const { return hardOneRadius_; }
  // The last estimate's stopping state (which rounds its halves were read at, their errors).
  [[nodiscard]] const CrossFitStopping& stopping() const { return stopping_; }

  // `hitDistances(directions, count, distances)` fills distances[0, count) with the first hit
  // along each unit direction of lanes [0, count), or +inf if none is within maxDistance()
  // (occlusionOnly(): any value below it for a hit). `basis` has the normal as its z column.
  template <typename HitDistances>
  void estimate(std::uint32_t pointSeed, const glm::mat3& basis, HitDistances&& hitDistances,
                AoEstimate& e) {
    const auto K = static_cast<std::size_t>(s_.replicates);
    const std::size_t R = s_.radii.size();
    for (std::size_t k = 0; k < K; ++k) seeds_[k] = hashCombine(pointSeed, static_cast<std::uint32_t>(k));
    std::fill(sums_.begin(), sums_.end(), 0.0);
    stopping_.start();
    e.visibility.assign(R, 0.0);
    e.stderr.assign(R, 0.0);

    const int perReplicateMax = std::max(1, s_.maxSamples / s_.replicates);
    int done = 0;
    int target = CrossFitStopping::firstRound(s_.replicates, s_.minSamples, s_.maxSamples, s_.targetStderr);
    while (true) {
      // One round: samples [done, target) of every replicate, replicate-major, 16 to a batch.
      // From 16 a replicate, a batch holds one replicate's consecutive samples or runs from
      // the end of one into the start of the next; smaller rounds put several replicates in
      // a batch (each lane carries its own sequence). The samples are the same either way.
      const int round = target - done;
      if (round >= kSampleLanes) {
        std::size_t k = 0;
        int i = done;
        while (k < K) {
          const int left = target - i;
          if (left >= kSampleLanes || k + 1 == K) {
            const int count = std::min(left, kSampleLanes);
            if (s_.sampler == AoSampler::OwenSobol) {
              owenSobol2(seeds_[k], static_cast<std::uint32_t>(i), bits_);
            } else {
              random2(seeds_[k], static_cast<std::uint32_t>(i), bits_);
            }
            traceBatch(count, count, static_cast<int>(k), static_cast<int>(k), basis, hitDistances);
            i += count;
          } else {
            if (s_.sampler == AoSampler::OwenSobol) {
              owenSobol2(seeds_[k], static_cast<std::uint32_t>(i), seeds_[k + 1], static_cast<std::uint32_t>(done), left, bits_);
            } else {
              random2(seeds_[k], static_cast<std::uint32_t>(i), seeds_[k + 1], static_cast<std::uint32_t>(done), left, bits_);
            }
            traceBatch(kSampleLanes, left, static_cast<int>(k), static_cast<int>(k + 1), basis, hitDistances);
            ++k;
            i = done + (kSampleLanes - left);
          }
          if (i == target) ++k, i = done;
        }
      } else {
        const int total = static_cast<int>(K) * round;
        for (int first = 0; first < total; first += kSampleLanes) {
          if (s_.sampler == AoSampler::OwenSobol) {
            owenSobol2(seeds_.data(), s_.replicates, first, round, static_cast<std::uint32_t>(done), bits_);
          } else {
            random2(seeds_.data(), s_.replicates, first, round, static_cast<std::uint32_t>(done), bits_);
          }
          const int count = std::min(kSampleLanes, total - first);
          for (int l = 0, k = first / round, r = first % round; l < count; ++l) {
            owner_[l] = k;
            if (++r == round) r = 0, ++k;
          }
          traceLanes(count, basis, hitDistances);
        }
      }
      done = target;

      const bool last = done >= perReplicateMax;
      if (stopping_.round(done, sums_, ranges_, last)) break;
      target = std::min(perReplicateMax, 2 * done);
    }
    for (std::size_t j = 0; j < R; ++j) {
      e.visibility[j] = std::clamp(stopping_.value(static_cast<int>(j)), 0.0, 1.0);
      e.stderr[j] = stopping_.stderr(static_cast<int>(j));
    }
    e.samples = done * s_.replicates;
  }

  template <typename HitDistances>
  [[nodiscard]] AoEstimate estimate(std::uint32_t pointSeed, const glm::mat3& basis,
                                    HitDistances&& hitDistances) {
    AoEstimate e;
    estimate(pointSeed, basis, hitDistances, e);
    return e;
  }

 private:
  static AoSettings validated(AoSettings s) {
    s.validate();
    return s;
  }

  // bits_ holds the batch's points: lanes [0, split) of replicate a, [split, count) of b.
  template <typename HitDistances>
  void traceBatch(int count, int split, int a, int b, const glm::mat3& basis, HitDistances& hitDistances) {
    hemisphereDirections(map_, bits_, basis, directions_);
    hitDistances(static_cast<const DirectionLanes&>(directions_), count, distances_);
    if (hardOneRadius_) {
      int openA = 0, openB = 0;
      for (int l = 0; l < kSampleLanes; ++l) {
        const int open = l < count && distances_[l] >= rmax_ ? 1 : 0;
        (l < split ? openA : openB) += open;
      }
      sums_[static_cast<std::size_t>(a)] += openA;
      sums_[static_cast<std::size_t>(b)] += openB;
      return;
    }
    for (int l = 0; l < count; ++l) accumulate(l < split ? a : b, distances_[l]);
  }

  // bits_ holds the batch's points, owner_ their replicates.
  template <typename HitDistances>
  void traceLanes(int count, const glm::mat3& basis, HitDistances& hitDistances) {
    hemisphereDirections(map_, bits_, basis, directions_);
    hitDistances(static_cast<const DirectionLanes&>(directions_), count, distances_);
    for (int l = 0; l < count; ++l) accumulate(owner_[l], distances_[l]);
  }

  void accumulate(int replicate, float distance) {
    const std::size_t R = s_.radii.size();
    double* sums = &sums_[static_cast<std::size_t>(replicate) * R];
    for (std::size_t j = 0; j < R; ++j) sums[j] += aoContribution(s_.weighting, distance, s_.radii[j]);
  }

  AoSettings s_;
  float rmax_ = 0.0f;
  HemisphereMap map_ = HemisphereMap::Cosine;
  bool hardOneRadius_ = false;
  std::vector<std::uint32_t> seeds_;  // per replicate
  std::vector<double> sums_;          // per replicate and radius
  std::vector<double> ranges_;
  CrossFitStopping stopping_;
  int owner_[kSampleLanes] = {};      // the replicate of each lane
  SampleBits bits_{};
  DirectionLanes directions_{};
  alignas(64) float distances_[kSampleLanes] = {};
};

}  // namespace fxt
