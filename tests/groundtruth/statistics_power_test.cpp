// Statistics tests with the power to see the errors they guard against: E[z^2] against Student's
// (K - 1) / (K - 3) where a stderr over K instead of K - 1 moves it 7 standard errors; coverage
// at K = 4, where the same bias moves it 17; the ray offset held from both sides; and the
// floor-wall closed form 4 km from the origin, where an offset too large loses the contact
// shadow and one too small shadows the floor itself. Everything goes through public APIs (the
// estimator with an exact occluder, the integrator through Embree).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>

#include "core/sampling.h"
#include "groundtruth/ao_estimator.h"
#include "groundtruth/ao_integrator.h"
#include "groundtruth/embree_device.h"
#include "groundtruth/gbuffer.h"
#include "groundtruth/mb_estimator.h"
#include "scenes/scene_library.h"

namespace fxt::statistics_power_test {
namespace {

constexpr double kPi = std::numbers::pi;

// A wall at distance a (in units of the radius) along -y: blocked iff -w_y > a; the cosine-
// weighted visibility is 1 - (acos a - a sqrt(1 - a^2)) / pi.
auto wallOracle(double a) {
  return [a](const DirectionLanes& d, int count, float* out) {
    for (int i = 0; i < count; ++i) out[i] = -d.y[i] > a ? 0.0f : kInfinity;
  };
}
double wallVisibility(double a) { return 1.0 - (std::acos(a) - a * std::sqrt(1.0 - a * a)) / kPi; }

// P(|T| < t) for Student's t with 3 degrees of freedom, in closed form.
double studentT3Within(double t) {
  const double u = t / std::sqrt(3.0);
  return (2.0 / kPi) * (u / (1.0 + u * u) + std::atan(u));
}

struct ZStats {
  double meanZ2 = 0.0;   // E[(error / stderr)^2]
  double within2 = 0.0;  // P(|error| <= 2 stderr)
};

// `points` independent pixels, K replicates of `perReplicate` independent uniform directions
// each (Random: the replicate means are then nearly normal, so error / stderr is Student's t
// with K - 1 degrees of freedom), no adaptive stopping.
ZStats measure(int replicates, int perReplicate, int points, double a) {
  AoSettings s;
  s.sampler = AoSampler::Random;
  s.radii = {1.0};
  s.replicates = replicates;
  s.minSamples = s.maxSamples = replicates * perReplicate;
  s.targetStderr = 0.0;
  const double truth = wallVisibility(a);
  AoEstimator estimator(s);
  double z2 = 0.0;
  int within = 0;
  for (int p = 0; p < points; ++p) {
    const AoEstimate e = estimator.estimate(hash32(static_cast<std::uint32_t>(p) + 77u), glm::mat3(1.0f), wallOracle(a));
    const double z = (e.visibility[0] - truth) / e.stderr[0];
    z2 += z * z;
    within += std::abs(z) <= 2.0;
  }
  return {z2 / points, double(within) / points};
}

TEST(StatisticsPower, MeanSquaredZIsStudentsAtEightAndSixteenReplicates) {
  // E[t_nu^2] = nu / (nu - 2) = (K - 1) / (K - 3). Its standard error over N points is
  // sqrt(Var t^2 / N), Var t^2 = 2 nu^2 (nu - 1) / ((nu - 2)^2 (nu - 4)): 2.8 / sqrt(N) at
  // K = 8, 1.8 / sqrt(N) at K = 16. A variance over K instead of K - 1 multiplies E[z^2] by
  // K / (K - 1): +0.2 at K = 8 (10 SE at N = 20000), +0.077 at K = 16 (6 SE).
  const int points = 20000;
  for (int k : {8, 16}) {
    const ZStats z = measure(k, 48, points, 0.3);
    const double nu = k - 1.0;
    const double expected = (k - 1.0) / (k - 3.0);
    const double se = std::sqrt(2.0 * nu * nu * (nu - 1.0) / ((nu - 2.0) * (nu - 2.0) * (nu - 4.0)) / points);
    std::cout << "[ measured ] K=" << k << ": E[z^2] " << z.meanZ2 << " (Student " << expected << ", SE " << se
              << "), within 2 SE " << z.within2 << "\n";
    EXPECT_NEAR(z.meanZ2, expected, 3.0 * se) << "K = " << k;
  }
}

TEST(StatisticsPower, CoverageAtFourReplicatesIsStudentsWithThreeDegrees) {
  // At K = 4, P(|t_3| < 2) = 0.8607; a stderr over K instead of K - 1 (sqrt(3/4) smaller) gives
  // P(|t_3| < 2 sqrt(3/4)) = 0.8183, and a normal instead of Student 0.9545. The binomial SE of
  // the coverage over 20000 points is 0.0025: the tolerance, 0.01, is 4 of them and a quarter of
  // the K vs K - 1 effect.
  const int points = 20000;
  const ZStats z = measure(4, 48, points, 0.3);
  const double expected = studentT3Within(2.0);
  EXPECT_NEAR(expected, 0.8607, 1e-4);
  EXPECT_NEAR(studentT3Within(2.0 * std::sqrt(0.75)), 0.8183, 1e-4);
  std::cout << "[ measured ] K=4: within 2 SE " << z.within2 << " (Student " << expected << ")\n";
  EXPECT_NEAR(z.within2, expected, 0.01);
}

TEST(StatisticsPower, MotionBlurFloorIsCalibratedOnASingleEdgeWhereTheFullFloorIsNot) {
  // One edge crossing the pixel at a random fraction f of the shutter: color 1 before, 0 after,
  // truth f. Stratified times leave each replicate one random stratum across the edge, so its
  // replicates often agree and the resolution floor decides the error bar (mb_estimator.h).
  // The chosen floor (sqrt(6 E[f (1 - f)]) = 0.53 of AO's for 8 agreeing draws) gives the
  // coverage and the rms ratio of Student's t15; the full floor of AO (the alternative the docs
  // reject) overstates the error where replicates agree: measured 0.9545 within 2 sigma and an
  // rms stderr / rms error of 1.054 with it, against 0.9361 and 1.000 with the chosen floor
  // (t15: 0.936 and 1). The tolerances, 0.008 and 0.03, are under half those gaps; 0.008 is 4.7
  // binomial SEs (0.0017 over 20000 points).
  MbSettings s;
  const int points = 20000;
  int within = 0;
  double err2 = 0.0, se2 = 0.0;
  for (int p = 0; p < points; ++p) {
    const std::uint32_t seed = hash32(static_cast<std::uint32_t>(p) + 1234u);
    const double f = 0.05 + 0.9 * (hash32(seed) / 4294967296.0);
    const MbEstimate e = estimateShutterAverage(s, seed, [&](std::span<const double> u, std::span<dvec3> colors) {
      for (std::size_t i = 0; i < u.size(); ++i) colors[i] = dvec3(u[i] < f ? 1.0 : 0.0);
    });
    const double err = e.color.r - f;
    within += std::abs(err) <= 2.0 * e.stderr.r;
    err2 += err * err;
    se2 += e.stderr.r * e.stderr.r;
  }
  const double coverage = double(within) / points, ratio = std::sqrt(se2 / err2);
  std::cout << "[ measured ] single edge, motion-blur floor: within 2 sigma " << coverage
            << ", rms stderr / rms error " << ratio << "\n";
  EXPECT_NEAR(coverage, 0.936, 0.008);
  EXPECT_NEAR(ratio, 1.0, 0.03);
}

TEST(StatisticsPower, RayOffsetIsBoundedFromBothSides) {
  // Below: the offset must clear the float rounding of a hit point, half an ulp of its largest
  // coordinate (an ulp of m is 2^(floor(log2 m) - 23)); 4 ulps of margin. Above: it must not
  // eat contact shadows: at most 64 ulps, and 1e-4 near the origin (a tenth of a millimeter in
  // the scenes' meters).
  for (double m : {0.0, 1e-3, 0.7, 1.0, 3.0, 100.0, 4000.0, 4096.0, 1e5, 1e6}) {
    for (const dvec3& p : {dvec3(m, 0, 0), dvec3(0, -m, 0), dvec3(0.5 * m, 0.25 * m, -m)}) {
      const double offset = AmbientOcclusionIntegrator::rayOffset(p);
      const double ulp = m > 0.0 ? std::ldexp(1.0, std::ilogb(m) - 23) : 0.0;
      EXPECT_GE(offset, 4.0 * ulp) << "m = " << m;
      EXPECT_GE(offset, 1e-6) << "m = " << m;
      EXPECT_LE(offset, 64.0 * ulp + 1e-4) << "m = " << m;
    }
  }
}

TEST(StatisticsPower, FloorWallClosedFormHoldsFourKilometersFromTheOrigin) {
  // floor-wall moved 4 km along x (the corner line): distances to the corner are unchanged,
  // but a float position is now known to ~0.5 mm. The cosine closed form must still hold by
  // the z-test of the integrator's own tests, and open floor must read exactly 1.
  Scene scene = loadScene("floor-wall");
  scene.resolution = {80, 45};
  for (auto& node : scene.nodes) {
    if (node.parent < 0) node.track.rest.translation.x += 4000.0;
  }
  EmbreeDevice device;
  RayScene rays(scene, device);
  const Image gbuffer = renderGBuffer(rays);
  AoSettings s;
  s.radii = {0.25, 1.0};
  const AoResult result = AmbientOcclusionIntegrator(rays, s).render(gbuffer);
  auto id = gbuffer.channel(gbuffer::kObjectId);
  auto px = gbuffer.channel(gbuffer::kPosition[0]);
  for (std::size_t j = 0; j < s.radii.size(); ++j) {
    auto v = result.images[j].channel(aochannel::kVisibility);
    auto se = result.images[j].channel(aochannel::kStderr);
    double errorSum = 0.0, varianceSum = 0.0;
    int occluded = 0, open = 0;
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (std::isnan(v[i])) continue;
      EXPECT_GT(px[i], 3990.0f) << "the scene must have moved";
      const bool floor = id[i] == 0.0f;
      const double d = floor ? gbuffer.channel(gbuffer::kPosition[2])[i] : gbuffer.channel(gbuffer::kPosition[1])[i];
      const double a = d / s.radii[j];
      if (a >= 1.0) {
        EXPECT_EQ(v[i], 1.0f) << "open surface at pixel " << i;
        ++open;
        continue;
      }
      ++occluded;
      EXPECT_NEAR(v[i], wallVisibility(a), 8.0 * se[i] + 0.02) << "pixel " << i;
      errorSum += v[i] - wallVisibility(a);
      varianceSum += double(se[i]) * se[i];
    }
    ASSERT_GT(occluded, 200);
    ASSERT_GT(open, 200);
    const double z = errorSum / std::sqrt(varianceSum);
    std::cout << "[ measured ] 4 km out, r = " << s.radii[j] << ": z " << z << " over " << occluded << " pixels\n";
    EXPECT_LT(std::abs(z), 4.0) << "r = " << s.radii[j];
  }
}

}  // namespace
}  // namespace fxt::statistics_power_test
