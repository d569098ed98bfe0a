// The AO estimator alone, on a synthetic occluder with a closed form (no ray tracer): are its
// error bars what they claim?
#include "groundtruth/ao_estimator.h"

#include <gtest/gtest.h>

#include <iostream>

namespace fxt::ao_estimator_test {
namespace {

// A wall at distance a (in units of the radius) along -y: blocked iff -w_y > a.
auto wallOracle(double a) {
  return [a](const DirectionLanes& d, int count, float* out) {
    for (int i = 0; i < count; ++i) out[i] = -d.y[i] > a ? 0.0f : kInfinity;
  };
}

AoEstimate estimateAo(const AoSettings& s, std::uint32_t seed, auto oracle) {
  return AoEstimator(s).estimate(seed, glm::mat3(1.0f), oracle);
}

TEST(AoEstimator, ErrorBarsFollowStudentsT) {
  // A wall at distance a = 0.49 r: blocked iff -w_y > a, V = 1 - (acos a - a sqrt(1-a^2))/pi.
  // With 16 replicates, error / stderr is t-distributed with 15 degrees of freedom:
  // P(|t| < 2) = 0.936 and E[t^2] = 15/13.
  const double a = 0.49;
  const double truth = 1.0 - (std::acos(a) - a * std::sqrt(1.0 - a * a)) / kPi;
  for (AoSampler sampler : {AoSampler::OwenSobol, AoSampler::Random}) {
    for (int n : {256, 2048}) {
      AoSettings s;
      s.sampler = sampler;
      s.radii = {1.0};
      s.minSamples = s.maxSamples = n;
      s.targetStderr = 0.0;
      double z2 = 0.0, se2 = 0.0, err2 = 0.0;
      int within = 0;
      const int points = 1500;
      for (int p = 0; p < points; ++p) {
        const AoEstimate e = estimateAo(s, hash32(static_cast<std::uint32_t>(p)), wallOracle(a));
        const double err = e.visibility[0] - truth;
        z2 += err * err / (e.stderr[0] * e.stderr[0]);
        se2 += e.stderr[0] * e.stderr[0];
        err2 += err * err;
        within += std::abs(err) <= 2.0 * e.stderr[0];
      }
      const double coverage = double(within) / points;
      SCOPED_TRACE(std::string(toString(sampler)) + " n=" + std::to_string(n));
      std::cout << "[ measured ] " << toString(sampler) << " n=" << n << ": within 2 sigma " << coverage
                << ", E[z^2] " << z2 / points << ", rms stderr / rms error "
                << std::sqrt(se2 / err2) << "\n";
      EXPECT_NEAR(coverage, 0.936, 0.025);
      EXPECT_NEAR(std::sqrt(se2 / err2), 1.0, 0.1);
    }
  }
}

TEST(AoEstimator, AdaptiveSamplingStopsAtTheTargetOrTheBudget) {
  AoSettings s;
  s.radii = {1.0};
  s.targetStderr = 0.004;
  auto wall = wallOracle(0.3);
  const AoEstimate e = estimateAo(s, 5, wall);
  EXPECT_LE(e.stderr[0], s.targetStderr);
  EXPECT_GT(e.samples, s.minSamples);
  s.maxSamples = 128;
  const AoEstimate capped = estimateAo(s, 5, wall);
  EXPECT_EQ(capped.samples, 128);
  // Nothing in the way: stops as soon as the resolution floor meets the target: a half's
  // floor 1 / (m sqrt(48)) within sqrt(2) of 0.004 from m = 25.5 on, so the rounds are
  // stretched to 7, 14, 28 per replicate (CrossFitStopping::firstRound). The floor of both
  // halves together is sqrt(16 / 6) / n.
  s.maxSamples = 4096;
  const AoEstimate open = estimateAo(s, 5, wallOracle(2.0));
  EXPECT_EQ(open.visibility[0], 1.0);
  EXPECT_EQ(open.samples, 16 * 28);
  EXPECT_NEAR(open.stderr[0], std::sqrt(16.0 / 6.0) / (16 * 28), 1e-15);
}

}  // namespace
}  // namespace fxt::ao_estimator_test
