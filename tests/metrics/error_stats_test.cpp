// Error statistics and pooling: known answers (identity, constant offset, Gaussian noise of
// known sigma), exact percentiles, channel pooling, and the non-finite policy.
#include "metrics/error_stats.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "metrics/pooling.h"
#include "synthetic.h"

namespace fxt::metrics::error_stats_test {
namespace {

using fxt::testing::planeImage;
using fxt::testing::Rng;
using ::testing::HasSubstr;

constexpr int kW = 256, kH = 256;

Image randomAo(std::uint64_t seed, int w = kW, int h = kH) {
  Rng rng(seed);
  // Multiples of 1/1024 in [0, 0.75]: sums with dyadic offsets stay exact in float.
  return planeImage(w, h, "ao.V",
                    [&](int, int) { return std::floor(rng.uniform() * 768.0) / 1024.0; });
}

ErrorStats stats(const Image& ref, const Image& cand, const Mask& mask, double peak = 1.0) {
  return errorStats(channelSet(ref, {"ao.V"}), channelSet(cand, {"ao.V"}), mask, {peak});
}

TEST(ErrorStats, IdenticalImagesHaveNoError) {
  const Image a = randomAo(1);
  const ErrorStats s = stats(a, a, Mask("all", kW, kH, true));
  EXPECT_EQ(s.samples, std::size_t(kW) * kH);
  EXPECT_EQ(s.mse, 0.0);
  EXPECT_EQ(s.rmse, 0.0);
  EXPECT_EQ(s.mae, 0.0);
  EXPECT_EQ(s.bias, 0.0);
  EXPECT_EQ(s.maxAbs, 0.0);
  EXPECT_EQ(s.p50, 0.0);
  EXPECT_EQ(s.p99, 0.0);
  EXPECT_TRUE(std::isinf(s.psnr) && s.psnr > 0.0);
}

TEST(ErrorStats, ConstantOffsetIsBiasAndEveryMagnitude) {
  const Image ref = randomAo(2);
  for (double offset : {0.125, -0.0625}) {
    Image cand = ref;
    for (float& v : cand.channel("ao.V")) v += static_cast<float>(offset);
    const ErrorStats s = stats(ref, cand, Mask("all", kW, kH, true));
    EXPECT_EQ(s.bias, offset);
    EXPECT_EQ(s.rmse, std::abs(offset));
    EXPECT_EQ(s.mae, std::abs(offset));
    EXPECT_EQ(s.maxAbs, std::abs(offset));
    EXPECT_EQ(s.p50, std::abs(offset));
    EXPECT_EQ(s.p95, std::abs(offset));
    EXPECT_EQ(s.p99, std::abs(offset));
    EXPECT_NEAR(s.psnr, -20.0 * std::log10(std::abs(offset)), 1e-12);
    // A stated peak: PSNR against 255 is 20 log10(255) higher.
    EXPECT_NEAR(stats(ref, cand, Mask("all", kW, kH, true), 255.0).psnr - s.psnr,
                20.0 * std::log10(255.0), 1e-9);
  }
}

TEST(ErrorStats, GaussianNoiseOfKnownSigma) {
  // Candidate = reference + N(0, sigma^2), unclipped. With n samples the MSE has relative
  // standard deviation sqrt(2/n), so PSNR = 10 log10(1/sigma^2) within (10/ln 10) sqrt(2/n)
  // dB per standard deviation; we allow four. |error| is half-normal: MAE = sigma sqrt(2/pi),
  // the p-th percentile is sigma Phi^-1((1 + p)/2), each with its own sampling error.
  const double sigma = 0.05;
  const Image ref = randomAo(3);
  Image cand = ref;
  Rng rng(4);
  for (float& v : cand.channel("ao.V")) v = static_cast<float>(v + sigma * rng.normal());
  const ErrorStats s = stats(ref, cand, Mask("all", kW, kH, true));
  const double n = double(kW) * kH;
  const double psnrSd = 10.0 / std::log(10.0) * std::sqrt(2.0 / n);
  EXPECT_NEAR(s.psnr, 10.0 * std::log10(1.0 / (sigma * sigma)), 4.0 * psnrSd);
  EXPECT_NEAR(s.rmse, sigma, 4.0 * sigma * std::sqrt(0.5 / n));
  EXPECT_NEAR(s.mae, sigma * std::sqrt(2.0 / kPi), 4.0 * sigma * std::sqrt((1.0 - 2.0 / kPi) / n));
  EXPECT_NEAR(s.bias, 0.0, 4.0 * sigma / std::sqrt(n));
  // Quantile q of |Z| at probability p: sd = sqrt(p (1 - p) / n) / (2 phi(q)).
  auto quantileSd = [&](double p, double q) {
    const double density = 2.0 * std::exp(-0.5 * q * q) / std::sqrt(2.0 * kPi);
    return sigma * std::sqrt(p * (1.0 - p) / n) / density;
  };
  EXPECT_NEAR(s.p50, sigma * 0.6744897502, 4.0 * quantileSd(0.50, 0.6744897502));
  EXPECT_NEAR(s.p95, sigma * 1.9599639845, 4.0 * quantileSd(0.95, 1.9599639845));
  EXPECT_NEAR(s.p99, sigma * 2.5758293035, 4.0 * quantileSd(0.99, 2.5758293035));
}

TEST(Pooling, PercentilesAreExactLinearBetweenClosestRanks) {
  std::vector<double> four{4.0, 1.0, 3.0, 2.0};
  EXPECT_EQ(percentile(four, 0.0), 1.0);
  EXPECT_EQ(percentile(four, 50.0), 2.5);
  EXPECT_EQ(percentile(four, 100.0), 4.0);
  EXPECT_DOUBLE_EQ(percentile(four, 95.0), 3.85);  // h = 2.85
  // Against a full sort on random data, for many p.
  Rng rng(5);
  std::vector<double> values(1001);
  for (double& v : values) v = rng.uniform();
  std::vector<double> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  for (double p : {0.0, 1.0, 12.5, 50.0, 95.0, 99.0, 99.9, 100.0}) {
    const double h = 1000.0 * p / 100.0;
    const auto lo = static_cast<std::size_t>(std::floor(h));
    const double expected = lo + 1 < sorted.size()
                                ? sorted[lo] + (h - double(lo)) * (sorted[lo + 1] - sorted[lo])
                                : sorted[lo];
    EXPECT_EQ(percentile(values, p), expected) << "p = " << p;
  }
  std::vector<double> none;
  EXPECT_THROW((void)percentile(none, 50.0), Error);
  EXPECT_THROW((void)percentile(four, 101.0), Error);
}

TEST(ErrorStats, ChannelsPoolAsSamples) {
  // Three channels off by 0.125, 0.25, 0.5 everywhere: every (pixel, channel) counts once.
  const int w = 10, h = 10;
  Image ref(w, h), cand(w, h);
  const double offsets[3] = {0.125, 0.25, 0.5};
  const char* names[3] = {"color.R", "color.G", "color.B"};
  for (int c = 0; c < 3; ++c) {
    ref.addChannel(names[c], 0.25f);
    cand.addChannel(names[c], static_cast<float>(0.25 + offsets[c]));
  }
  const std::vector<std::string> rgb{names[0], names[1], names[2]};
  const ErrorStats s =
      errorStats(channelSet(ref, rgb), channelSet(cand, rgb), Mask("all", w, h, true));
  EXPECT_EQ(s.samples, 300u);
  EXPECT_DOUBLE_EQ(s.mse, (0.125 * 0.125 + 0.25 * 0.25 + 0.5 * 0.5) / 3.0);  // mean of channel MSEs
  EXPECT_DOUBLE_EQ(s.bias, (0.125 + 0.25 + 0.5) / 3.0);
  EXPECT_DOUBLE_EQ(s.mae, s.bias);
  EXPECT_EQ(s.maxAbs, 0.5);
  EXPECT_EQ(s.p50, 0.25);  // the middle of the pooled ranks, not a mean of channel medians
  EXPECT_EQ(s.p99, 0.5);
}

TEST(ErrorStats, OnlyTheMaskCountsAndNonFiniteInsideItIsAnError) {
  const Image ref = randomAo(6, 8, 4);
  Image cand = ref;
  cand.channel("ao.V")[cand.index(7, 3)] = std::nanf("");  // outside the mask below
  cand.channel("ao.V")[cand.index(6, 3)] += 0.5f;          // outside too
  Mask left("left", 8, 4, true);
  left.set(7, 3, false);
  left.set(6, 3, false);
  EXPECT_EQ(stats(ref, cand, left).maxAbs, 0.0);

  left.set(7, 3, true);
  try {
    (void)stats(ref, cand, left);
    FAIL() << "NaN inside the mask accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("candidate channel 'ao.V'"));
    EXPECT_THAT(e.what(), HasSubstr("(7, 3)"));
    EXPECT_THAT(e.what(), HasSubstr("'left'"));
  }
}

TEST(ErrorStats, RejectsMismatchedShapesEmptyMasksAndBadPeaks) {
  const Image a = randomAo(7, 8, 4), b = randomAo(7, 4, 4);
  try {
    (void)stats(a, b, Mask("all", 8, 4, true));
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("reference 8x4 (ao.V) vs candidate 4x4 (ao.V)"));
  }
  EXPECT_THROW((void)stats(a, a, Mask("none", 8, 4, false)), Error);
  EXPECT_THROW((void)stats(a, a, Mask("small", 4, 4, true)), Error);
  EXPECT_THROW((void)stats(a, a, Mask("all", 8, 4, true), 0.0), Error);
  EXPECT_THROW((void)stats(a, a, Mask("all", 8, 4, true), NAN), Error);
}

}  // namespace
}  // namespace fxt::metrics::error_stats_test
