// Noise-aware MSE on synthetic truth + known GT noise: a hand-computed case, unbiasedness, and
// the interval's coverage over many independent draws of the GT noise (the image fixed, as
// the interval is conditional on it), with the noise's sigma known and estimated.
#include "metrics/noise_aware.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <iostream>

#include "core/error.h"
#include "synthetic.h"

namespace fxt::metrics::noise_aware_test {
namespace {

using fxt::testing::Rng;
using ::testing::HasSubstr;

struct Scene {
  Image truth, shader, gt;  // gt carries "ao.V" and "ao.stderr"
  double trueMse = 0.0;
};

// A fixed truth and shader (error delta varies over the image, as a real one does), and
// per-pixel GT noise levels from 0.005 to 0.05.
Scene makeScene(int w, int h, double biasScale) {
  Scene s{Image(w, h), Image(w, h), Image(w, h)};
  auto t = s.truth.addChannel("ao.V");
  auto sh = s.shader.addChannel("ao.V");
  s.gt.addChannel("ao.V");
  auto se = s.gt.addChannel("ao.stderr");
  Rng rng(99);
  double sum = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    t[i] = static_cast<float>(0.3 + 0.6 * rng.uniform());
    const double delta = biasScale * (0.02 + 0.03 * std::sin(0.05 * double(i)));
    sh[i] = static_cast<float>(t[i] + delta);
    se[i] = static_cast<float>(0.005 + 0.045 * rng.uniform());
    const double d = double(sh[i]) - t[i];
    sum += d * d;
  }
  s.trueMse = sum / double(t.size());
  return s;
}

NoiseAwareMse evaluate(const Scene& s, const NoiseAwareSettings& settings = {}) {
  const Mask all("all", s.gt.width(), s.gt.height(), true);
  return noiseAwareMse(channelSet(s.gt, {"ao.V"}), channelSet(s.shader, {"ao.V"}),
                       channelSet(s.gt, {"ao.stderr"}), all, settings);
}

// GT = truth + sigma z: sigma known exactly.
void drawKnownNoise(Scene& s, Rng& rng) {
  auto g = s.gt.channel("ao.V");
  const auto t = s.truth.channel("ao.V");
  const auto se = s.gt.channel("ao.stderr");
  for (std::size_t i = 0; i < g.size(); ++i) g[i] = static_cast<float>(t[i] + se[i] * rng.normal());
}

// GT = the mean of R replicates of sd tau, and stderr = their sample sd / sqrt(R), as the AO
// truth computes it: sigma estimated with R - 1 degrees of freedom.
void drawReplicates(Scene& s, const std::vector<float>& tau, int replicates, Rng& rng) {
  auto g = s.gt.channel("ao.V");
  auto se = s.gt.channel("ao.stderr");
  const auto t = s.truth.channel("ao.V");
  for (std::size_t i = 0; i < g.size(); ++i) {
    double sum = 0.0, sumSq = 0.0;
    for (int k = 0; k < replicates; ++k) {
      const double r = t[i] + tau[i] * rng.normal();
      sum += r, sumSq += r * r;
    }
    const double mean = sum / replicates;
    const double var = (sumSq - replicates * mean * mean) / (replicates - 1);
    g[i] = static_cast<float>(mean);
    se[i] = static_cast<float>(std::sqrt(std::max(var, 0.0) / replicates));
  }
}

TEST(NoiseAwareMse, HandComputedTwoPixelCase) {
  // e = s - g = (0.1, -0.2), sigma = (0.05, 0.1):
  //   raw = (0.01 + 0.04) / 2, mean variance = (0.0025 + 0.01) / 2,
  //   Var = (4 e^2 s^2 - 2 s^4 summed) / N^2 = (1e-4 - 1.25e-5 + 1.6e-3 - 2e-4) / 4.
  Image gt(2, 1), shader(2, 1);
  auto g = gt.addChannel("ao.V"), se = gt.addChannel("ao.stderr");
  auto s = shader.addChannel("ao.V");
  g[0] = 0.5f, g[1] = 0.5f, s[0] = 0.6f, s[1] = 0.3f, se[0] = 0.05f, se[1] = 0.1f;
  const NoiseAwareMse r = noiseAwareMse(channelSet(gt, {"ao.V"}), channelSet(shader, {"ao.V"}),
                                        channelSet(gt, {"ao.stderr"}), Mask("all", 2, 1, true));
  EXPECT_EQ(r.samples, 2u);
  EXPECT_NEAR(r.rawMse, 0.025, 1e-8);
  EXPECT_NEAR(r.meanReferenceVariance, 0.00625, 1e-9);
  EXPECT_NEAR(r.mse, 0.01875, 1e-8);
  EXPECT_NEAR(r.standardError, std::sqrt(0.0014875) / 2.0, 1e-8);
  EXPECT_NEAR(r.lower, r.mse - 1.959963985 * r.standardError, 1e-8);
  EXPECT_NEAR(r.upper, r.mse + 1.959963985 * r.standardError, 1e-8);
  EXPECT_FALSE(r.resolved);  // two pixels cannot tell
}

TEST(NoiseAwareMse, NormalQuantiles) {
  EXPECT_NEAR(twoSidedNormalQuantile(0.95), 1.959963985, 1e-8);
  EXPECT_NEAR(twoSidedNormalQuantile(0.99), 2.575829304, 1e-8);
  EXPECT_NEAR(twoSidedNormalQuantile(0.6826894921), 1.0, 1e-8);
  EXPECT_THROW((void)twoSidedNormalQuantile(1.0), Error);
  EXPECT_THROW((void)twoSidedNormalQuantile(0.0), Error);
}

// Coverage over `trials` draws: with a 95% interval and 2000 trials, the binomial sd of the
// observed coverage is 0.0049; we accept 4 sd around nominal.
constexpr int kTrials = 2000;
constexpr double kCoverageTolerance = 0.02;

TEST(NoiseAwareMse, RecoversTheTrueMseWithNominalCoverageWhenSigmaIsKnown) {
  Scene s = makeScene(64, 64, 1.0);
  Rng rng(1);
  int covered = 0, rawCovered = 0;
  double sumMse = 0.0, sumRaw = 0.0, sumSe = 0.0, meanVar = 0.0;
  for (int t = 0; t < kTrials; ++t) {
    drawKnownNoise(s, rng);
    const NoiseAwareMse r = evaluate(s);
    covered += r.lower <= s.trueMse && s.trueMse <= r.upper;
    // The noise-blind MSE with the same interval width misses: it carries mean(sigma^2).
    rawCovered += std::abs(r.rawMse - s.trueMse) <= 1.96 * r.standardError;
    sumMse += r.mse, sumRaw += r.rawMse, sumSe += r.standardError;
    meanVar = r.meanReferenceVariance;
  }
  const double coverage = double(covered) / kTrials;
  std::cout << std::setprecision(4)
            << "[ measured ] noise-aware 95% interval, sigma known: coverage " << coverage
            << " over " << kTrials << " trials; true MSE " << s.trueMse << ", mean corrected "
            << sumMse / kTrials << ", mean raw " << sumRaw / kTrials << "\n";
  EXPECT_NEAR(coverage, 0.95, kCoverageTolerance);
  EXPECT_LT(double(rawCovered) / kTrials, 0.05);
  // Unbiased: the mean over trials sits within 4 of its standard errors of the truth.
  const double meanSe = sumSe / kTrials / std::sqrt(double(kTrials));
  EXPECT_NEAR(sumMse / kTrials, s.trueMse, 4.0 * meanSe);
  EXPECT_NEAR(sumRaw / kTrials - s.trueMse, meanVar, 4.0 * meanSe);
}

TEST(NoiseAwareMse, NominalCoverageWhenSigmaIsEstimatedFromReplicates) {
  const int replicates = 16;
  Scene s = makeScene(32, 32, 1.0);
  // Replicate sd tau = sigma sqrt(R), so the GT mean has the scene's stderr.
  std::vector<float> tau;
  for (float se : s.gt.channel("ao.stderr")) tau.push_back(se * std::sqrt(float(replicates)));
  Rng rng(2);
  int covered = 0;
  for (int t = 0; t < kTrials; ++t) {
    drawReplicates(s, tau, replicates, rng);
    const NoiseAwareMse r = evaluate(s, {0.95, replicates - 1.0});
    covered += r.lower <= s.trueMse && s.trueMse <= r.upper;
  }
  const double coverage = double(covered) / kTrials;
  std::cout << std::setprecision(4) << "[ measured ] noise-aware 95% interval, sigma from "
            << replicates << " replicates (nu = 15): coverage " << coverage << " over " << kTrials
            << " trials\n";
  EXPECT_NEAR(coverage, 0.95, kCoverageTolerance);
}

TEST(NoiseAwareMse, APerfectShaderIsReportedAsUnresolvedNotAsNegativeError) {
  // s = t: the true MSE is 0, the corrected one scatters around it, below 0 about half the time.
  Scene s = makeScene(32, 32, 0.0);
  Rng rng(3);
  int negative = 0, resolved = 0, covered = 0;
  const int trials = 400;
  for (int t = 0; t < trials; ++t) {
    drawKnownNoise(s, rng);
    const NoiseAwareMse r = evaluate(s);
    if (r.mse < 0.0) {
      ++negative;
      EXPECT_EQ(r.clampedRmse(), 0.0);
    }
    resolved += r.resolved;
    covered += r.lower <= 0.0 && 0.0 <= r.upper;
  }
  EXPECT_GT(negative, trials / 3);
  EXPECT_LT(negative, 2 * trials / 3);
  EXPECT_LT(resolved, trials / 10);  // ~2.5% by chance
  EXPECT_GT(covered, trials * 9 / 10);
}

TEST(NoiseAwareMse, RejectsNegativeStderrMismatchesAndBadSettings) {
  Scene s = makeScene(8, 8, 1.0);
  s.gt.channel("ao.stderr")[s.gt.index(2, 3)] = -0.01f;
  try {
    (void)evaluate(s);
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("ao.stderr"));
    EXPECT_THAT(e.what(), HasSubstr("(2, 3)"));
  }
  s.gt.channel("ao.stderr")[s.gt.index(2, 3)] = std::nanf("");
  EXPECT_THROW((void)evaluate(s), Error);
  s = makeScene(8, 8, 1.0);
  EXPECT_THROW((void)evaluate(s, {1.5, std::nullopt}), Error);
  EXPECT_THROW((void)evaluate(s, {0.95, 0.5}), Error);
  Image small(4, 4);
  small.addChannel("ao.stderr", 0.01f);
  EXPECT_THROW((void)noiseAwareMse(channelSet(s.gt, {"ao.V"}), channelSet(s.shader, {"ao.V"}),
                                   channelSet(small, {"ao.stderr"}), Mask("all", 8, 8, true)),
               Error);
}

}  // namespace
}  // namespace fxt::metrics::noise_aware_test
