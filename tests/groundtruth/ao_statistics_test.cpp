// Is the AO truth's adaptive stopping honest? Against two closed forms (a floor beside a wall,
// a floor point in a box corner), first with the estimator alone on many points (an exact
// occlusion oracle, no ray tracer), then end to end through Embree on scenes: in every bin of
// the distance to the occluder the mean error is within 2 standard errors of zero (and, with
// enough points to resolve it, under 1e-4), and over occluded points the counts of |z| > 4
// and |z| > 6 are within 2x of what Student's t with K - 1 degrees of freedom predicts.
// docs/ground-truth-statistics.md explains the rule these tests hold to.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include <fmt/format.h>

#include "groundtruth/ao_estimator.h"
#include "groundtruth/ao_integrator.h"
#include "groundtruth/gbuffer.h"
#include "support/scene_json.h"

namespace fxt::ao_statistics_test {
namespace {

// ---- closed forms --------------------------------------------------------------------------

// Cosine-weighted directions project to points uniform on the unit disk (Malley), and a plane
// perpendicular to the surface at distance d blocks, within radius r, exactly the directions
// whose component toward it exceeds a = d / r: the disk beyond the chord x = a.
double diskSegment(double a) {  // area of {x > a} in the unit disk
  if (a >= 1.0) return 0.0;
  return std::acos(a) - a * std::sqrt(1.0 - a * a);
}
double wallVisibility(double a) { return 1.0 - diskSegment(a) / kPi; }

// Two perpendicular walls at a and b (a box corner seen from its floor, or from either wall:
// the other two faces are perpendicular to it and to each other). A ray leaves the quadrant
// through whichever plane it meets first, so it is blocked iff w_x > a or w_y > b; the two
// segments overlap in {x > a, y > b}, of area Int_a^sqrt(1 - b^2) (sqrt(1 - x^2) - b) dx.
double cornerVisibility(double a, double b) {
  double overlap = 0.0;
  if (a * a + b * b < 1.0) {
    auto F = [](double x) { return 0.5 * (x * std::sqrt(1.0 - x * x) + std::asin(x)); };
    const double top = std::sqrt(1.0 - b * b);
    overlap = F(top) - F(a) - b * (top - a);
  }
  return 1.0 - (diskSegment(a) + diskSegment(b) - overlap) / kPi;
}

TEST(AoStatistics, CornerClosedFormMatchesQuadrature) {
  // The oracle the corner tests rely on, checked against brute force on the disk.
  const int n = 2000;
  for (auto [a, b] : {std::pair{0.1, 0.2}, {0.5, 0.5}, {0.7, 0.8}, {0.3, 1.5}, {0.0, 0.0}}) {
    int open = 0, inside = 0;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        const double x = -1.0 + (i + 0.5) * 2.0 / n, y = -1.0 + (j + 0.5) * 2.0 / n;
        if (x * x + y * y >= 1.0) continue;
        ++inside;
        open += !(x > a || y > b);
      }
    }
    EXPECT_NEAR(cornerVisibility(a, b), double(open) / inside, 2e-4) << a << " " << b;
  }
  EXPECT_DOUBLE_EQ(cornerVisibility(0.4, 2.0), wallVisibility(0.4));
}

// P(|T| > x) for Student's t with nu degrees of freedom, by Simpson's rule on t = x / s.
double studentTail(double x, double nu) {
  const double c = std::exp(std::lgamma((nu + 1) / 2) - std::lgamma(nu / 2)) / std::sqrt(nu * kPi);
  auto density = [&](double t) { return c * std::pow(1.0 + t * t / nu, -(nu + 1) / 2); };
  const int n = 4000;
  double sum = 0.0;
  for (int i = 1; i <= n; ++i) {
    const double s = static_cast<double>(i) / n;
    sum += density(x / s) * x / (s * s) * (i == n ? 1.0 : (i % 2 ? 4.0 : 2.0));
  }
  return 2.0 * sum / (3.0 * n);
}

TEST(AoStatistics, StudentTailIsRight) {
  EXPECT_NEAR(studentTail(2.0, 15), 0.06393, 1e-4);  // tables: 2 P(t15 > 2) = 0.0639
  EXPECT_NEAR(studentTail(1.96, 1e6), 0.05, 1e-4);
}

// The smallest n with P(Poisson(mean) <= n) >= 0.999.
int poissonQuantile999(double mean) {
  double p = std::exp(-mean), cdf = p;
  int n = 0;
  while (cdf < 0.999) p *= mean / ++n, cdf += p;
  return n;
}

// How many points the estimator tests use: FXTRUTH_STATS_SCALE times the default (1).
int scaled(int points) {
  const char* scale = std::getenv("FXTRUTH_STATS_SCALE");
  return scale ? points * std::max(1, std::atoi(scale)) : points;
}

// ---- the rule's own tails ------------------------------------------------------------------

// What the cross-fitted rule does to error / stderr where nothing is discrete: K replicate
// means exactly normal, their variance falling by 2^-decay a doubling (nested: each round's
// mean is the next one's plus independent noise), each point's scale such that its halves
// would meet the target at a round uniform in [0, 5], no floor. Selection still works on the
// halves' spreads: halves read at the round where both stopped have spreads selected small
// there, halves read apart large ones; each half's mean is exactly t at its reading, but the
// mixture of the two is heavier-tailed than one t, which the rule's factors for the two cases
// (CrossFitStopping::kTogether, kApart) correct. The tests compare against this besides t15.
struct NullTails {
  double p4 = 0.0, p6 = 0.0, apart = 0.0, rms = 0.0;  // rates per point; rms z
  double variance = 0.0;                               // rms stderr / rms error
};
NullTails crossFitNull(int points, double decay, int replicates) {
  std::mt19937_64 rng(0x5eed0fu);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform;
  const double target = 1.0, beta = std::pow(2.0, -decay);
  CrossFitStopping rule(replicates, 1, target);
  std::vector<double> sums(static_cast<std::size_t>(replicates)), y(sums.size());
  const std::vector<double> range(2, 0.0);  // no resolution floor
  NullTails t;
  double sumZ2 = 0.0, sumError2 = 0.0, sumStderr2 = 0.0;
  for (int p = 0; p < points; ++p) {
    // A half's stderr is sd / sqrt(K/2); it meets sqrt(2) target at round `meets`.
    const double meets = 5.0 * uniform(rng);
    double var = 2.0 * target * target * (replicates / 2) * std::pow(2.0, decay * meets);
    for (double& v : y) v = std::sqrt(var) * normal(rng);
    rule.start();
    for (int r = 0;; ++r) {
      if (r > 0) {
        var *= beta;
        for (double& v : y) v = beta * v + std::sqrt(var * (1.0 - beta)) * normal(rng);
      }
      const double m = std::ldexp(1.0, r);
      for (std::size_t k = 0; k < y.size(); ++k) sums[k] = m * y[k];
      if (rule.round(static_cast<int>(m), sums, range, r == 24)) break;
    }
    const double z = rule.value(0) / rule.stderr(0);
    sumZ2 += z * z;
    sumError2 += rule.value(0) * rule.value(0);
    sumStderr2 += rule.stderr(0) * rule.stderr(0);
    t.p4 += std::abs(z) > 4.0;
    t.p6 += std::abs(z) > 6.0;
    t.apart += rule.readRound(0) != rule.readRound(1);
  }
  t.p4 /= points, t.p6 /= points, t.apart /= points, t.rms = std::sqrt(sumZ2 / points);
  t.variance = std::sqrt(sumStderr2 / sumError2);
  return t;
}

// The null the Judge compares with: variance falling as n^-1.5 (Owen-scrambled Sobol on an
// indicator with an edge), 1.6M points (fixed seed: the same prediction every run; 40 points
// past 6 sigma, so the prediction's own noise is 16% there).
const NullTails& ruleNull() {
  static const NullTails null = crossFitNull(1600000, 1.5, 16);
  return null;
}

TEST(AoStatistics, CrossFitRuleTailsUnderAGaussianNull) {
  // With no discreteness at all the rule's claimed variance is unbiased (rms stderr / rms
  // error 1: what the noise-aware MSE subtracts) and its error / stderr has t15's tails: the
  // factors for halves read together and apart were solved for those two conditions. Without
  // them (both 1) the variance is as right but |z| > 4 comes 1.24x and |z| > 6 2x t15's rate
  // (docs/ground-truth-statistics.md), which the bounds below reject.
  const NullTails& t = ruleNull();
  const double t4 = studentTail(4.0, 15), t6 = studentTail(6.0, 15);
  std::cout << "[ measured ] Gaussian null: halves read apart " << t.apart << ", rms stderr / rms error " << t.variance
            << ", rms z " << t.rms << ", |z| > 4 " << t.p4 << " (t15 " << t4 << "), |z| > 6 " << t.p6 << " (t15 " << t6
            << ")\n";
  EXPECT_NEAR(t.variance, 1.0, 0.02) << "the claimed variance is unbiased";
  EXPECT_NEAR(t.rms, std::sqrt(15.0 / 13.0), 0.05) << "t15's E[z^2] is 15 / 13";
  EXPECT_GT(t.p4, 0.75 * t4);
  EXPECT_LT(t.p4, 1.15 * t4);
  EXPECT_LT(t.p6, 1.5 * t6);
}

// ---- the judgement --------------------------------------------------------------------------

// Errors binned by the distance to the occluder (a = d / r), and the z tails over occluded points.
class Judge {
 public:
  Judge(std::string name, int replicates) : name_(std::move(name)), dof_(replicates - 1) {
    const double edges[] = {0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.97, 1.0};
    for (int i = 0; i + 1 < 12; ++i) bins_.push_back({edges[i], edges[i + 1]});
  }

  // `halves`: where known, whether the point's halves were read at one round (1) or apart (2).
  void add(double a, double estimate, double truth, double stderr, int halves = 0) {
    if (truth == 1.0) {
      ++open_;
      openWrong_ += estimate != 1.0;
      return;
    }
    const double error = estimate - truth, z = error / stderr;
    ++occluded_;
    z4_ += std::abs(z) > 4.0;
    z6_ += std::abs(z) > 6.0;
    if (halves > 0) {
      Group& g = halves == 2 ? apart_ : together_;
      ++g.n;
      g.z4 += std::abs(z) > 4.0;
      g.z6 += std::abs(z) > 6.0;
    }
    for (Bin& b : bins_) {
      if (a >= b.lo && a < b.hi) ++b.n, b.sum += error, b.sum2 += error * error;
    }
  }

  // Per bin, the mean error in standard errors of the bin mean (z). Unbiased bins give z
  // standard normal: over the bins, sum z^2 is chi-squared and no |z| should pass 3.5 (one
  // bin in 2000 does); each of the biases this guards against (5e-4 to 1.5e-3 before the
  // fix) was 10 or more SE at these sizes. `resolve`: also |mean| under 1e-4 but for noise.
  void expectHonest(bool resolve, int minOccluded) const {
    SCOPED_TRACE(name_);
    EXPECT_GE(occluded_, minOccluded);
    EXPECT_EQ(openWrong_, 0) << "points out of the occluder's reach must read exactly 1";
    std::cout << "[ measured ] " << name_ << ": " << occluded_ << " occluded, " << open_ << " open\n";
    double chi2 = 0.0;
    int bins = 0, within2 = 0;
    for (const Bin& b : bins_) {
      if (b.n < 30) continue;
      const double mean = b.sum / b.n;
      const double se = std::sqrt(std::max(0.0, b.sum2 / b.n - mean * mean) / (b.n - 1));
      const double z = mean / se;
      std::cout << "[ measured ]   a in [" << b.lo << ", " << b.hi << "): " << b.n << " points, mean error "
                << mean << " (" << z << " SE)\n";
      chi2 += z * z;
      ++bins;
      within2 += std::abs(z) <= 2.0;
      EXPECT_LE(std::abs(z), 3.5) << "bin [" << b.lo << ", " << b.hi << ")";
      // Not above 1e-4 by more than noise (FXTRUTH_STATS_SCALE=16 resolves it: see the doc).
      if (resolve) {
        EXPECT_LT(std::abs(mean), 1e-4 + 2.0 * se) << "bin [" << b.lo << ", " << b.hi << ")";
      }
    }
    // Wilson-Hilferty: the 0.999 quantile of chi-squared with `bins` degrees of freedom.
    const double q = bins * std::pow(1.0 - 2.0 / (9.0 * bins) + 3.09 * std::sqrt(2.0 / (9.0 * bins)), 3.0);
    std::cout << "[ measured ]   " << within2 << " of " << bins << " bins within 2 SE; sum z^2 " << chi2
              << " (chi2 " << bins << " 0.999 quantile " << q << ")\n";
    EXPECT_LT(chi2, q);
    const double p4 = occluded_ * studentTail(4.0, dof_), p6 = occluded_ * studentTail(6.0, dof_);
    std::cout << "[ measured ]   |z| > 4: " << z4_ << " (t" << dof_ << " predicts " << p4 << "), |z| > 6: " << z6_
              << " (" << p6 << ")\n";
    EXPECT_GE(p4, 15.0) << "too few points for the tail test";
    EXPECT_LE(z4_, 2.0 * p4);
    EXPECT_GE(z4_, 0.5 * p4);
    // Few |z| > 6 are expected (1 or 2): within 2x of that, allowing for the count's own
    // Poisson noise (the 0.999 quantile at twice the prediction). Before the fix: 37 for 2.
    EXPECT_LE(z6_, poissonQuantile999(2.0 * p6));
    // Against what the rule itself does to normal replicates (crossFitNull): the same tails
    // within 2x, at 6 sigma up to the Poisson noise of the count. An unseen-event tail, or
    // any other failure of the error bar beyond the rule's own selection, shows here.
    const NullTails& null = ruleNull();
    const double n4 = occluded_ * null.p4, n6 = occluded_ * null.p6;
    std::cout << "[ measured ]   the rule's Gaussian null predicts |z| > 4: " << n4 << ", |z| > 6: " << n6 << "\n";
    EXPECT_LE(z4_, 2.0 * n4);
    EXPECT_GE(z4_, 0.5 * n4);
    EXPECT_LE(z6_, poissonQuantile999(2.0 * n6));
    // By how the halves were read: at one round their spreads were selected small there (both
    // met the rule), apart large ones (crossFitNull); the factors of the rule share the tails
    // between the two, the together group keeps the larger part.
    if (together_.n + apart_.n > 0) {
      for (const auto& [what, g] : {std::pair{"halves read together", &together_}, {"halves read apart", &apart_}}) {
        std::cout << "[ measured ]   " << what << ": " << g->n << " points, |z| > 4: " << g->z4 << " (t" << dof_ << " "
                  << g->n * studentTail(4.0, dof_) << "), |z| > 6: " << g->z6 << " (" << g->n * studentTail(6.0, dof_)
                  << ")\n";
      }
    }
  }

 private:
  struct Bin {
    double lo, hi;
    int n = 0;
    double sum = 0.0, sum2 = 0.0;
  };
  std::string name_;
  int dof_;
  std::vector<Bin> bins_;
  int occluded_ = 0, open_ = 0, openWrong_ = 0, z4_ = 0, z6_ = 0;
  struct Group {
    int n = 0, z4 = 0, z6 = 0;
  };
  Group together_, apart_;
};

// 1 where the last estimate's halves were read at one round, 2 where apart.
int halvesOf(const AoEstimator& estimator) {
  const CrossFitStopping& st = estimator.stopping();
  return st.readRound(0) == st.readRound(1) ? 1 : 2;
}

// ---- the estimator alone, many points ----------------------------------------------------

AoSettings budget(double target) {
  AoSettings s;
  s.radii = {1.0};  // a = d: the oracle works in units of the radius
  s.targetStderr = target;
  s.maxSamples = 1 << 16;
  return s;
}

// Points at a in [0, 1.05), evenly spread (the last 5% out of reach: exactly 1).
TEST(AoStatistics, WallEstimatorIsUnbiasedAndHonestInEveryBin) {
  for (auto [target, n] : {std::pair{0.01, 200000}, {0.003, 40000}}) {
    const int points = scaled(n);
    AoEstimator estimator(budget(target));
    Judge judge("wall, estimator, target " + std::to_string(target), estimator.settings().replicates);
    AoEstimate e;
    for (int p = 0; p < points; ++p) {
      const double a = 1.05 * (p + 0.5) / points;
      estimator.estimate(hash32(static_cast<std::uint32_t>(p) ^ 0x5eedu), glm::mat3(1.0f),
                         [a](const DirectionLanes& d, int count, float* out) {
                           for (int i = 0; i < count; ++i) out[i] = d.x[i] > a ? 0.0f : kInfinity;
                         },
                         e);
      judge.add(a, e.visibility[0], wallVisibility(a), e.stderr[0], halvesOf(estimator));
    }
    judge.expectHonest(true, points * 9 / 10);
  }
}


// Points of the unit square [0, 1.05)^2 in a, b (a few out of both walls' reach), binned by
// the nearer wall.
TEST(AoStatistics, BoxCornerEstimatorIsUnbiasedAndHonestInEveryBin) {
  for (auto [target, n] : {std::pair{0.01, 150000}, {0.003, 30000}}) {
    const int points = scaled(n);
    AoEstimator estimator(budget(target));
    Judge judge("box corner, estimator, target " + std::to_string(target), estimator.settings().replicates);
    AoEstimate e;
    for (int p = 0; p < points; ++p) {
      const auto seed = hash32(static_cast<std::uint32_t>(p) ^ 0xc0ffeeu);
      const double a = 1.05 * (seed >> 8) * 0x1p-24, b = 1.05 * (hash32(seed) >> 8) * 0x1p-24;
      estimator.estimate(seed, glm::mat3(1.0f),
                         [a, b](const DirectionLanes& d, int count, float* out) {
                           for (int i = 0; i < count; ++i) out[i] = d.x[i] > a || d.y[i] > b ? 0.0f : kInfinity;
                         },
                         e);
      judge.add(std::min(a, b), e.visibility[0], cornerVisibility(a, b), e.stderr[0], halvesOf(estimator));
    }
    judge.expectHonest(true, points * 8 / 10);
  }
}

// ---- end to end: Embree, the integrator, the G-buffer's points ---------------------------

// floor-wall's geometry (a floor meeting a wall), the camera framing the corner: within 1.2
// `scale` of it on both planes. Columns see the same distances (the planes' lines of equal
// distance are parallel to the image rows), so the image is tall and narrow.
Scene floorWallCorner(double scale, int width, int height) {
  return testing::sceneFromJson(fmt::format(R"({{"resolution": [{}, {}], "effects": ["ao"],
    "camera": {{"position": [0, {}, {}], "look_at": [0, {}, {}], "fov_y_deg": 70, "near": 0.01, "far": 500}},
    "objects": [{{"name": "floor", "shape": "plane", "size": [400, 400]}},
                {{"name": "wall", "shape": "quad", "size": [400, 100], "transform": {{"translation": [0, 50, 0]}}}}]}})",
    width, height, 1.3 * scale, 1.5 * scale, 0.42 * scale, 0.42 * scale));
}

// A box corner: the floor and two walls (x = 0 facing +x, z = 0 facing +z), seen from inside.
// Every visible point has the other two faces perpendicular to it and to each other.
Scene boxCorner(double r, int width, int height) {
  return testing::sceneFromJson(fmt::format(R"({{"resolution": [{}, {}], "effects": ["ao"],
    "camera": {{"position": [{}, {}, {}], "look_at": [{}, {}, {}], "fov_y_deg": 70, "near": {}, "far": 500}},
    "objects": [{{"name": "floor", "shape": "plane", "size": [400, 400]}},
                {{"name": "wall x", "shape": "quad", "size": [400, 400],
                  "transform": {{"translation": [0, 200, 0], "rotation_deg": [0, 90, 0]}}}},
                {{"name": "wall z", "shape": "quad", "size": [400, 400], "transform": {{"translation": [0, 200, 0]}}}}]}})",
    width, height, 1.7 * r, 1.4 * r, 1.7 * r, 0.4 * r, 0.3 * r, 0.4 * r, 0.01 * r));
}

struct SceneRun {
  Scene scene;
  EmbreeDevice device;
  std::unique_ptr<RayScene> rays;
  Image gbuffer;
  explicit SceneRun(Scene s) : scene(std::move(s)) {
    rays = std::make_unique<RayScene>(scene, device);
    gbuffer = renderGBuffer(*rays);
  }
  [[nodiscard]] dvec3 position(std::size_t i) const {
    return {gbuffer.channel(gbuffer::kPosition[0])[i], gbuffer.channel(gbuffer::kPosition[1])[i],
            gbuffer.channel(gbuffer::kPosition[2])[i]};
  }
  [[nodiscard]] int object(std::size_t i) const { return static_cast<int>(gbuffer.channel(gbuffer::kObjectId)[i]); }
};

void expectSceneHonest(const SceneRun& run, double r, double target, const std::string& name,
                       double (*truth)(const SceneRun&, std::size_t, double r, double& a)) {
  AoSettings s;
  s.radii = {r};
  s.targetStderr = target;
  s.maxSamples = 1 << 16;
  const Image image = AmbientOcclusionIntegrator(*run.rays, s).render(run.gbuffer).images[0];
  Judge judge(fmt::format("{} scene, r {}, target {}", name, r, target), s.replicates);
  auto v = image.channel(aochannel::kVisibility);
  auto se = image.channel(aochannel::kStderr);
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (std::isnan(v[i])) continue;
    double a = 0.0;
    const double expected = truth(run, i, r, a);
    judge.add(a, v[i], expected, se[i]);
  }
  judge.expectHonest(false, 13000);
}

// The distance to the other plane: z on the floor (object 0), y on the wall.
double floorWallTruth(const SceneRun& run, std::size_t i, double r, double& a) {
  const dvec3 p = run.position(i);
  a = (run.object(i) == 0 ? p.z : p.y) / r;
  return wallVisibility(a);
}

TEST(AoStatistics, FloorWallSceneIsUnbiasedAndHonestAtBothRadii) {
  // At r = 1 the corner framed to 1.2 r (a fifth of the pixels out of reach), at r = 0.3 to
  // 0.48 (two fifths): different pixels, different distances.
  for (auto [r, scale, width, height] : {std::tuple{1.0, 1.0, 60, 400}, {0.3, 0.4, 64, 480}}) {
    const SceneRun run(floorWallCorner(scale, width, height));
    for (double target : {0.01, 0.003}) expectSceneHonest(run, r, target, "floor-wall", floorWallTruth);
  }
}

// The two planes other than the pixel's: on the floor x and z, on wall x (x = 0) y and z, on
// wall z (z = 0) x and y. Binned by the nearer.
double boxCornerTruth(const SceneRun& run, std::size_t i, double r, double& nearer) {
  const dvec3 p = run.position(i);
  const int id = run.object(i);
  const double a = (id == 1 ? p.y : p.x) / r, b = (id == 0 ? p.z : id == 1 ? p.z : p.y) / r;
  nearer = std::min(a, b);
  return cornerVisibility(a, b);
}

TEST(AoStatistics, BoxCornerSceneIsUnbiasedAndHonest) {
  const SceneRun run(boxCorner(1.0, 160, 160));
  for (double target : {0.01, 0.003}) expectSceneHonest(run, 1.0, target, "box corner", boxCornerTruth);
}

}  // namespace
}  // namespace fxt::ao_statistics_test
