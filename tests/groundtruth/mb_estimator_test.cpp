// The shutter-average estimator alone, on radiance functions of time with closed-form
// averages (no ray tracer): are its error bars what they claim, does stratification in time
// pay, and does it stop where it should?
#include "groundtruth/mb_estimator.h"

#include <gtest/gtest.h>

#include <iostream>

namespace fxt::mb_estimator_test {
namespace {

// An object covering the pixel while the shutter fraction u is in (a, b): color 0 there,
// 1 elsewhere (a black box crossing a white wall). The average is 1 - (b - a).
auto crossing(double a, double b) {
  return [a, b](std::span<const double> u, std::span<dvec3> colors) {
    for (std::size_t i = 0; i < u.size(); ++i) colors[i] = dvec3(u[i] > a && u[i] < b ? 0.0 : 1.0);
  };
}

MbSettings fixedBudget(AoSampler sampler, int samples) {
  MbSettings s;
  s.sampler = sampler;
  s.minSamples = s.maxSamples = samples;
  s.targetStderr = 0.0;
  return s;
}

TEST(MbEstimator, ErrorBarsFollowStudentsT) {
  // With 16 replicates, error / stderr is t-distributed with 15 degrees of freedom when the
  // replicate means are close to normal: P(|t| < 2) = 0.936. Each point moves the edges
  // against the strata (a per-point offset), as pixels along a blurred edge do.
  for (AoSampler sampler : {AoSampler::OwenSobol, AoSampler::Random}) {
    for (int n : {256, 2048}) {
      const MbSettings s = fixedBudget(sampler, n);
      double se2 = 0.0, err2 = 0.0;
      int within = 0;
      const int points = 1500;
      for (int p = 0; p < points; ++p) {
        const double a = 0.1 + 0.3 * (p + 0.5) / points, b = a + 0.43;
        const MbEstimate e = estimateShutterAverage(s, hash32(static_cast<std::uint32_t>(p)), crossing(a, b));
        const double err = e.color.r - (1.0 - (b - a));
        se2 += e.stderr.r * e.stderr.r;
        err2 += err * err;
        within += std::abs(err) <= 2.0 * e.stderr.r;
      }
      const double coverage = double(within) / points;
      SCOPED_TRACE(std::string(toString(sampler)) + " n=" + std::to_string(n));
      std::cout << "[ measured ] " << toString(sampler) << " n=" << n << ": within 2 sigma " << coverage
                << ", rms stderr / rms error " << std::sqrt(se2 / err2) << "\n";
      EXPECT_NEAR(coverage, 0.936, 0.03);
      EXPECT_NEAR(std::sqrt(se2 / err2), 1.0, 0.1);
    }
  }
}

double rmse(AoSampler sampler, int samples) {
  const MbSettings s = fixedBudget(sampler, samples);
  double sum = 0.0;
  const int points = 400;
  for (int p = 0; p < points; ++p) {
    const double a = 0.05 + 0.5 * (p + 0.5) / points, b = a + 0.31;
    const double err = estimateShutterAverage(s, hash32(static_cast<std::uint32_t>(p) + 77u),
                                              crossing(a, b)).color.r - (1.0 - (b - a));
    sum += err * err;
  }
  return std::sqrt(sum / points);
}

TEST(MbEstimator, StratifiedTimesConvergeAsOneOverN) {
  // A step in time is one discontinuity per edge: stratified times leave only the strata
  // holding an edge random, so the error falls as 1/n; independent times as 1/sqrt(n).
  std::vector<double> logN, logOwen, logRandom;
  for (int n = 64; n <= 4096; n *= 4) {
    logN.push_back(std::log(n));
    logOwen.push_back(std::log(rmse(AoSampler::OwenSobol, n)));
    logRandom.push_back(std::log(rmse(AoSampler::Random, n)));
  }
  const double so = (logOwen.back() - logOwen.front()) / (logN.back() - logN.front());
  const double sr = (logRandom.back() - logRandom.front()) / (logN.back() - logN.front());
  std::cout << "[ measured ] log-log RMSE slope over 64..4096 samples: random " << sr
            << ", owen-sobol " << so << "\n";
  EXPECT_NEAR(sr, -0.5, 0.08);
  EXPECT_NEAR(so, -1.0, 0.1);
}

TEST(MbEstimator, ConstantRadianceIsExact) {
  // Sums of one float value in double are exact (24-bit values, far fewer than 2^29 terms),
  // so a pixel nothing crosses is its sharp color to the bit, not merely close.
  const vec3 value(0.1f, 0.7f, 1.0f / 3.0f);
  MbSettings s;
  s.maxSamples = 1 << 14;
  s.targetStderr = 0.0;
  const MbEstimate e = estimateShutterAverage(s, 9, [&](std::span<const double>, std::span<dvec3> colors) {
    for (auto& c : colors) c = dvec3(value);
  });
  EXPECT_EQ(vec3(e.color), value);
  EXPECT_EQ(e.samples, s.maxSamples);
  // Zero spread: only the resolution floor of the unit step, sqrt(K / 6) / N.
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(e.stderr[c], std::sqrt(s.replicates / 6.0) / s.maxSamples, 1e-15);
}

TEST(MbEstimator, AdaptiveSamplingStopsAtTheTargetOrTheBudget) {
  MbSettings s;
  s.targetStderr = 0.002;
  s.sampler = AoSampler::Random;  // converges slowly: the target, not the floor, decides
  s.maxSamples = 1 << 16;
  const MbEstimate e = estimateShutterAverage(s, 5, crossing(0.2, 0.6));
  // Each half stops within sqrt(2) of the target and is read where the other stopped
  // (stopping_rule.h): within the target unless the halves stopped apart.
  EXPECT_LE(e.maxStderr(), 1.6 * s.targetStderr);
  EXPECT_GT(e.samples, 4096);
  s.maxSamples = 512;
  const MbEstimate capped = estimateShutterAverage(s, 5, crossing(0.2, 0.6));
  EXPECT_EQ(capped.samples, 512);
  EXPECT_GT(capped.maxStderr(), s.targetStderr);
  // Nothing crosses: stops as soon as the floor of the unit step meets the target, at 28 per
  // replicate (as AO's: rounds of 7, 14, 28).
  s = MbSettings{};
  s.targetStderr = 0.004;
  const MbEstimate still = estimateShutterAverage(s, 5, crossing(2.0, 3.0));
  EXPECT_EQ(still.color, dvec3(1.0));
  EXPECT_EQ(still.samples, 16 * 28);
}

TEST(MbEstimator, LowContrastChannelsClaimTheirOwnError) {
  // A block crossing a wall, the two alike in green, close in red, far apart in blue: each
  // channel's error is its contrast times the coverage error, and so must be its error bar.
  // (The unseen-event term of earlier versions was one size for all three: green claimed an
  // error it cannot have, red twenty times its own.) Points move the edges against the strata.
  const dvec3 block(0.30, 0.5, 0.1), wall(0.32, 0.5, 0.9);
  MbSettings s;
  s.targetStderr = 0.005;
  s.maxSamples = 1 << 14;
  dvec3 err2(0.0), se2(0.0);
  glm::ivec3 within(0);
  const int points = 1500;
  for (int p = 0; p < points; ++p) {
    const double a = 0.1 + 0.3 * (p + 0.5) / points, b = a + 0.43;
    const MbEstimate e = estimateShutterAverage(s, hash32(static_cast<std::uint32_t>(p) + 3u),
                                                [&](std::span<const double> u, std::span<dvec3> colors) {
                                                  for (std::size_t i = 0; i < u.size(); ++i) {
                                                    colors[i] = u[i] > a && u[i] < b ? block : wall;
                                                  }
                                                });
    const dvec3 truth = wall + (block - wall) * (b - a);
    for (int c = 0; c < 3; ++c) {
      const double err = e.color[c] - truth[c];
      err2[c] += err * err;
      se2[c] += e.stderr[c] * e.stderr[c];
      within[c] += std::abs(err) <= 2.0 * e.stderr[c] + 1e-12;
    }
    EXPECT_EQ(e.stderr.g, 0.0) << "green never changes: nothing to be wrong about";
    EXPECT_NEAR(e.color.g, 0.5, 1e-12);
  }
  for (int c : {0, 2}) {
    const double ratio = std::sqrt(se2[c] / err2[c]), coverage = double(within[c]) / points;
    std::cout << "[ measured ] channel " << c << ": within 2 sigma " << coverage << ", rms stderr / rms error "
              << ratio << "\n";
    EXPECT_NEAR(ratio, 1.0, 0.2) << "channel " << c;
    EXPECT_NEAR(coverage, 0.936, 0.04) << "channel " << c;
  }
}

TEST(MbEstimator, TimesCoverTheShutterAndDifferPerPixel) {
  // Owen-Sobol dimension 0: each replicate's first 2^k times fall one in each 1/2^k of the
  // shutter, and two pixels' replicates see different times.
  MbSettings s;  // 64 samples first (4 per replicate), then doubling to 32 per replicate
  s.maxSamples = 16 * 32;
  s.targetStderr = 0.0;
  std::vector<double> first, second;
  auto record = [](std::vector<double>& out) {
    return [&out](std::span<const double> u, std::span<dvec3> colors) {
      out.insert(out.end(), u.begin(), u.end());
      for (auto& c : colors) c = dvec3(0.0);
    };
  };
  (void)estimateShutterAverage(s, 1, record(first));
  (void)estimateShutterAverage(s, 2, record(second));
  ASSERT_EQ(first.size(), 512u);
  // The rounds are 4, 4, 8, 16 per replicate; gather replicate 0's 32 times.
  std::vector<int> strata(32, 0);
  std::size_t offset = 0;
  for (int round : {4, 4, 8, 16}) {
    for (int i = 0; i < round; ++i) {
      const double u = first[offset + static_cast<std::size_t>(i)];
      ASSERT_TRUE(u >= 0.0 && u < 1.0);
      ++strata[static_cast<std::size_t>(u * 32)];
    }
    offset += static_cast<std::size_t>(16 * round);
  }
  for (int count : strata) EXPECT_EQ(count, 1);
  EXPECT_NE(first, second);
}

TEST(MbEstimator, RoundFractionsAreTheScalarSequencesBitForBit) {
  // The 16-lane batches against OwenSobolSequence / RandomSequence one sample at a time:
  // rounds under 16 (several replicates to a batch), of 16, and past 16 with a ragged end.
  for (AoSampler sampler : {AoSampler::OwenSobol, AoSampler::Random}) {
    for (int replicates : {2, 5, 16, 17, 256}) {
      std::vector<std::uint32_t> seeds;
      for (int k = 0; k < replicates; ++k) seeds.push_back(hashCombine(0x5eedu, static_cast<std::uint32_t>(k)));
      for (const auto& [done, target] : std::vector<std::pair<int, int>>{{0, 1}, {0, 4}, {4, 8}, {8, 24}, {24, 48}, {16, 32}, {1000, 1037}}) {
        std::vector<double> batched;
        roundFractions(sampler, seeds, done, target, batched);
        ASSERT_EQ(batched.size(), seeds.size() * static_cast<std::size_t>(target - done));
        std::size_t j = 0;
        for (const std::uint32_t seed : seeds) {
          for (int i = done; i < target; ++i, ++j) {
            const auto index = static_cast<std::uint32_t>(i);
            const double scalar = sampler == AoSampler::OwenSobol ? OwenSobolSequence(seed).sample(index, 0)
                                                                  : RandomSequence(seed).sample(index, 0);
            ASSERT_EQ(batched[j], scalar) << toString(sampler) << ", " << replicates << " replicates, sample " << i
                                          << " of [" << done << ", " << target << ")";
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace fxt::mb_estimator_test
