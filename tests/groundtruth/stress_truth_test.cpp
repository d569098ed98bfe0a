// The ground truth of every stress family stays healthy at both ends of its own parameters and
// far from the origin: finite values and standard errors wherever a pixel has samples, and
// standard errors that are honest, i.e. a budget-limited truth lies within 2 sigma of an
// independent reference (another seed, 8 times the samples) at about 95% of the pixels.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "groundtruth/ao_integrator.h"
#include "groundtruth/ao_truth.h"
#include "groundtruth/embree_device.h"
#include "groundtruth/gbuffer.h"
#include "groundtruth/mb_integrator.h"
#include "groundtruth/mb_truth.h"
#include "scenes/stress_scene.h"

namespace fxt::stress_truth_test {
namespace {

constexpr int kWidth = 32, kHeight = 18;

// With 16 replicates the standard error is itself estimated from 15 degrees of freedom: the
// 2-sigma band of a t(15) covers 93.6%, so 0.88 leaves room for the few hundred pixels' spread.
constexpr double kMinCoverage = 0.88;

struct Health {
  int pixels = 0;      // with samples in both
  int nonFinite = 0;   // value or stderr not finite
  int covered = 0;     // |a - b| <= 2 sqrt(se_a^2 + se_b^2)
  int exact = 0;       // both exact (stderr 0 and equal): covered, counted apart
};

void tally(Health& h, float a, float seA, float b, float seB) {
  if (!std::isfinite(a) || !std::isfinite(seA)) {
    ++h.nonFinite;
    return;
  }
  const double band = 2.0 * std::sqrt(double(seA) * seA + double(seB) * seB);
  const double diff = std::abs(double(a) - b);
  h.exact += band == 0.0 && diff == 0.0;
  h.covered += diff <= band;
}

void expectHealthy(const Health& h, const std::string& what) {
  const double coverage = h.pixels ? double(h.covered) / h.pixels : 0.0;
  std::printf("%-56s %4d px, coverage %.3f (%d exact), non-finite %d\n", what.c_str(), h.pixels, coverage, h.exact,
              h.nonFinite);
  EXPECT_GT(h.pixels, 0) << what;
  EXPECT_EQ(h.nonFinite, 0) << what;
  EXPECT_GE(coverage, kMinCoverage) << what;
}

Health aoHealth(const Scene& scene, EmbreeDevice& device) {
  const RayScene rays(scene, device);
  const Image g = renderGBuffer(rays);
  AoSettings low;
  low.radii = scene.effects.aoRadii;
  low.targetStderr = 0.02;
  low.maxSamples = 256;
  low.seed = 1;
  AoSettings ref = low;
  ref.targetStderr = 0.0;
  ref.maxSamples = 2048;
  ref.seed = 2;
  const Image a = computeAoTruth(rays, low, AoReference::RayTraced, nullptr, &g).result.images.at(0);
  const Image b = computeAoTruth(rays, ref, AoReference::RayTraced, nullptr, &g).result.images.at(0);
  Health h;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      if (!(a.at(aochannel::kSamples, x, y) > 0.0f) || !(b.at(aochannel::kSamples, x, y) > 0.0f)) continue;
      ++h.pixels;
      tally(h, a.at(aochannel::kVisibility, x, y), a.at(aochannel::kStderr, x, y), b.at(aochannel::kVisibility, x, y),
            b.at(aochannel::kStderr, x, y));
    }
  }
  return h;
}

Health mbHealth(const Scene& scene, EmbreeDevice& device) {
  const RayScene rays(scene, device);
  MbSettings low;
  low.targetStderr = 0.02;
  low.maxSamples = 256;
  low.seed = 1;
  MbSettings ref = low;
  ref.targetStderr = 0.0;
  ref.maxSamples = 2048;
  ref.seed = 2;
  const Image a = computeMbTruth(rays, low, nullptr).blurred;
  const Image b = computeMbTruth(rays, ref, nullptr).blurred;
  Health h;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      ++h.pixels;
      // The worst channel: a pixel is covered when all three are.
      Health one;
      for (int c = 0; c < 3; ++c) {
        tally(one, a.at(mbchannel::kColor[c], x, y), a.at(mbchannel::kStderrChannel[c], x, y),
              b.at(mbchannel::kColor[c], x, y), b.at(mbchannel::kStderrChannel[c], x, y));
      }
      h.nonFinite += one.nonFinite > 0;
      h.covered += one.covered == 3;
      h.exact += one.exact == 3;
    }
  }
  return h;
}

TEST(StressTruth, FiniteWithHonestErrorsAtTheEndsOfEveryFamilysOwnParameters) {
  EmbreeDevice device;
  for (const StressFamily& family : stressFamilies()) {
    std::vector<StressPoint> points{{family.name, {}}, {family.name, {{"distance_m", 1e5}}}};
    for (const StressParameter& p : family.parameters) {
      if (p.name == "distance_m" || p.name == "exposure" || p.name == "near_far_ratio" || p.name == "width_px" ||
          p.name == "height_px") {
        continue;  // shared: the truth does not read near/far, sizes and exposure are the sweep's
      }
      points.push_back({family.name, {{p.name, p.min}}});
      points.push_back({family.name, {{p.name, p.max}}});
    }
    for (const StressPoint& point : points) {
      const std::string name = stressSceneName(point);
      SCOPED_TRACE(name);
      const Scene scene = stressScene(name, ivec2(kWidth, kHeight));
      if (family.ao) expectHealthy(aoHealth(scene, device), name + " ao");
      if (family.motionBlur && scene.hasMotion()) expectHealthy(mbHealth(scene, device), name + " mb");
    }
  }
}

}  // namespace
}  // namespace fxt::stress_truth_test
