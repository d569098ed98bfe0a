// The noise-aware MSE's interval where its degrees-of-freedom correction matters: a reference
// from 4 replicates (nu = 3) and a shader whose error is small next to the reference's noise,
// so the s^4 term carries the interval's width. With the correction, (nu - 1) / (nu + 2) = 0.4,
// the 95% interval covers the true MSE 95% of the time; without it the width is about half and
// the coverage falls near 0.7 (the tolerance is 0.02): a test that fails when the correction goes.
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <vector>

#include "metrics/noise_aware.h"
#include "synthetic.h"

namespace fxt::metrics::noise_aware_power_test {
namespace {

using fxt::testing::Rng;

struct Trial {
  Image gt, shader;
  std::vector<float> truth, tau;
  double trueMse = 0.0;
};

Trial makeTrial(int w, int h, double errorScale) {
  Trial t{Image(w, h), Image(w, h), {}, {}, 0.0};
  t.gt.addChannel("ao.V");
  t.gt.addChannel("ao.stderr");
  auto s = t.shader.addChannel("ao.V");
  Rng rng(7);
  double sum = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double v = 0.3 + 0.6 * rng.uniform();
    const double delta = errorScale * std::sin(0.07 * double(i));
    t.truth.push_back(static_cast<float>(v));
    s[i] = static_cast<float>(v + delta);
    t.tau.push_back(static_cast<float>(0.02 + 0.08 * rng.uniform()));  // one replicate's sd
    const double d = double(s[i]) - double(t.truth.back());
    sum += d * d;
  }
  t.trueMse = sum / double(s.size());
  return t;
}

// The reference: the mean of K replicates of sd tau, its stderr their sample sd / sqrt(K).
void drawReference(Trial& t, int replicates, Rng& rng) {
  auto g = t.gt.channel("ao.V");
  auto se = t.gt.channel("ao.stderr");
  for (std::size_t i = 0; i < g.size(); ++i) {
    double sum = 0.0, sumSq = 0.0;
    for (int k = 0; k < replicates; ++k) {
      const double r = t.truth[i] + t.tau[i] * rng.normal();
      sum += r, sumSq += r * r;
    }
    const double mean = sum / replicates;
    const double var = (sumSq - replicates * mean * mean) / (replicates - 1);
    g[i] = static_cast<float>(mean);
    se[i] = static_cast<float>(std::sqrt(std::max(var, 0.0) / replicates));
  }
}

double coverage(int replicates, std::optional<double> nu, double errorScale, int trials) {
  Trial t = makeTrial(32, 32, errorScale);
  const Mask all("all", 32, 32, true);
  Rng rng(11);
  int covered = 0;
  for (int k = 0; k < trials; ++k) {
    drawReference(t, replicates, rng);
    const NoiseAwareMse r = noiseAwareMse(channelSet(t.gt, {"ao.V"}), channelSet(t.shader, {"ao.V"}),
                                          channelSet(t.gt, {"ao.stderr"}), all, {0.95, nu});
    covered += r.lower <= t.trueMse && t.trueMse <= r.upper;
  }
  return double(covered) / trials;
}

TEST(StatisticsPower, NoiseAwareCoverageAtFourReplicatesNeedsTheNuCorrection) {
  const int trials = 2000;  // binomial SE of a 95% coverage: 0.0049
  // Shader error 0.005 against reference noise 0.01 to 0.05 per pixel.
  const double corrected = coverage(4, 3.0, 0.005, trials);
  const double uncorrected = coverage(4, std::nullopt, 0.005, trials);
  std::cout << std::setprecision(4) << "[ measured ] noise-aware 95% interval, 4 replicates: coverage "
            << corrected << " with nu = 3, " << uncorrected << " treating sigma as exact\n";
  EXPECT_NEAR(corrected, 0.95, 0.02);
  EXPECT_LT(uncorrected, 0.90) << "the correction must matter here, or this test has no power";
}

}  // namespace
}  // namespace fxt::metrics::noise_aware_power_test
