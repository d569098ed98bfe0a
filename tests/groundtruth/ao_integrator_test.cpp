// Ground-truth AO against closed forms, numerical integration, and its own error bars.
#include "groundtruth/ao_integrator.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <iostream>

#include "core/error.h"
#include "groundtruth/gbuffer.h"
#include "scenes/scene_library.h"
#include "support/scene_json.h"

namespace fxt::ao_integrator_test {
namespace {

using testing::sceneFromJson;

// Cosine-weighted directions project to points uniform on the unit disk, so the fraction
// blocked by a wall at distance d (radius r, a = d/r) is the disk segment beyond x = a.
double wallVisibilityCosine(double a) {
  if (a >= 1.0) return 1.0;
  return 1.0 - (std::acos(a) - a * std::sqrt(1.0 - a * a)) / kPi;
}
// Uniform directions: the x component is uniform on [-1, 1] (Archimedes), so 1 - (1 - a)/2.
double wallVisibilityUniform(double a) { return a >= 1.0 ? 1.0 : 0.5 * (1.0 + a); }
// Obscurance: 1 - E[max(1 - a/s, 0)] over s = -w_x with density (2/pi) sqrt(1 - s^2).
double wallVisibilityObscurance(double a) {
  if (a >= 1.0) return 1.0;
  const int n = 4000;  // Simpson on [a, 1]
  auto f = [&](double s) { return (1.0 - a / s) * (2.0 / kPi) * std::sqrt(std::max(0.0, 1.0 - s * s)); };
  const double h = (1.0 - a) / n;
  double sum = f(a) + f(1.0);
  for (int i = 1; i < n; ++i) sum += f(a + i * h) * (i % 2 ? 4.0 : 2.0);
  return 1.0 - sum * h / 3.0;
}

struct Rendered {
  Scene scene;
  EmbreeDevice device;
  std::unique_ptr<RayScene> rays;
  Image gbuffer;
  explicit Rendered(Scene s) : scene(std::move(s)) {
    rays = std::make_unique<RayScene>(scene, device);
    gbuffer = renderGBuffer(*rays);
  }
};

Scene floorWall(int w, int h) {
  Scene scene = loadScene("floor-wall");
  scene.resolution = {w, h};
  return scene;
}

// Distance to the other plane of the corner for each floor (id 0) or wall (id 1) pixel.
double cornerDistance(const Image& g, std::size_t i) {
  const bool floor = g.channel(gbuffer::kObjectId)[i] == 0.0f;
  return floor ? g.channel(gbuffer::kPosition[2])[i] : g.channel(gbuffer::kPosition[1])[i];
}

TEST(AoIntegrator, OpenPlaneIsExactlyOne) {
  Rendered r(sceneFromJson(R"({"resolution": [32, 24], "effects": ["ao"],
    "camera": {"position": [0, 3, 3], "look_at": [0, 0, 0]},
    "objects": [{"shape": "plane", "size": [1000, 1000]}]})"));
  AoSettings s;
  s.radii = {0.5, 5.0};
  const AoResult result = AmbientOcclusionIntegrator(*r.rays, s).render();
  for (const Image& image : result.images) {
    for (float v : image.channel(aochannel::kVisibility)) ASSERT_EQ(v, 1.0f);
    // Nothing was ever hit: the error is the resolution floor, sqrt(K / 6) / n for K
    // replicates (stopping_rule.h).
    auto n = image.channel(aochannel::kSamples);
    auto e = image.channel(aochannel::kStderr);
    for (std::size_t i = 0; i < e.size(); ++i) {
      ASSERT_NEAR(e[i], std::sqrt(s.replicates / 6.0) / n[i], 1e-7);
      ASSERT_LE(e[i], s.targetStderr);
    }
  }
}

TEST(AoIntegrator, SkyPixelsHaveNoValue) {
  Rendered r(floorWall(16, 9));
  Scene& scene = r.scene;
  (void)scene;
  AoSettings s;
  s.maxSamples = 64;
  const AoResult result = AmbientOcclusionIntegrator(*r.rays, s).render();
  auto depth = r.gbuffer.channel(gbuffer::kDepth);
  auto v = result.images[0].channel(aochannel::kVisibility);
  auto n = result.images[0].channel(aochannel::kSamples);
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (std::isinf(depth[i])) {
      EXPECT_TRUE(std::isnan(v[i]));
      EXPECT_EQ(n[i], 0.0f);
    } else {
      EXPECT_TRUE(v[i] >= 0.0f && v[i] <= 1.0f);
    }
  }
}

// A z-test over many pixels: the total error, divided by the root of the summed variances,
// is standard normal if the estimates are unbiased and the error bars honest.
void expectClosedForm(AoWeighting weighting, double (*truth)(double)) {
  Rendered r(floorWall(80, 45));
  AoSettings s;
  s.weighting = weighting;
  s.radii = {0.5, 1.0};
  const AoResult result = AmbientOcclusionIntegrator(*r.rays, s).render();
  for (std::size_t j = 0; j < s.radii.size(); ++j) {
    auto v = result.images[j].channel(aochannel::kVisibility);
    auto se = result.images[j].channel(aochannel::kStderr);
    double errorSum = 0.0, varianceSum = 0.0;
    int occluded = 0;
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (std::isnan(v[i])) continue;
      const double expected = truth(cornerDistance(r.gbuffer, i) / s.radii[j]);
      if (expected == 1.0) {
        ASSERT_EQ(v[i], 1.0f) << "out of reach of the corner: exactly one";
        continue;
      }
      ++occluded;
      // A guard against gross errors only (wrong geometry, wrong formula): the statistics are
      // judged by the z-test below, since in thousands of pixels a 6-sigma t-tail happens.
      EXPECT_NEAR(v[i], expected, 8.0 * se[i] + 0.02) << "pixel " << i;
      errorSum += v[i] - expected;
      varianceSum += double(se[i]) * se[i];
    }
    ASSERT_GT(occluded, 200);
    const double z = errorSum / std::sqrt(varianceSum);
    EXPECT_LT(std::abs(z), 4.0) << toString(weighting) << " r=" << s.radii[j] << " z=" << z;
  }
}

TEST(AoIntegrator, FloorNextToWallMatchesTheClosedFormCosine) {
  expectClosedForm(AoWeighting::Cosine, wallVisibilityCosine);
}
TEST(AoIntegrator, FloorNextToWallMatchesTheClosedFormUniform) {
  expectClosedForm(AoWeighting::Uniform, wallVisibilityUniform);
}
TEST(AoIntegrator, FloorNextToWallMatchesTheIntegratedObscurance) {
  expectClosedForm(AoWeighting::Obscurance, wallVisibilityObscurance);
}

TEST(AoIntegrator, FloorBesideASphereMatchesNumericalIntegration) {
  // A sphere of radius R resting on the floor, seen from a floor point at horizontal distance
  // D from the contact point: the cone to it (half-angle asin(R/L), L = sqrt(D^2 + R^2))
  // just touches the horizon, and brute-force quadrature of the blocked cosine-weighted
  // hemisphere (ray-sphere tests, no Embree) gives the reference; it agrees with the closed
  // form (R/L)^3 of a sphere's form factor.
  const double R = 0.5;
  Rendered r(sceneFromJson(R"({"resolution": [8, 8], "effects": ["ao"],
    "camera": {"position": [0, 3, 3], "look_at": [0, 0, 0]},
    "objects": [{"shape": "plane", "size": [1000, 1000]},
                {"shape": "sphere", "radius": 0.5, "segments": 512, "transform": {"translation": [0, 0.5, 0]}}]})"));
  AoSettings s;
  s.radii = {100.0};
  s.targetStderr = 0.001;
  s.maxSamples = 1 << 16;
  const AmbientOcclusionIntegrator ao(*r.rays, s);
  for (double D : {0.3, 0.6, 1.0, 2.0}) {
    const double L = std::sqrt(D * D + R * R);
    // Quadrature: theta x phi grid over the hemisphere, cos-weighted, midpoint rule.
    const dvec3 x(D, 0, 0), c(0, R, 0);
    const int nt = 1500, np = 3000;
    double blocked = 0.0;
    for (int it = 0; it < nt; ++it) {
      const double theta = (it + 0.5) * (kPi / 2) / nt;
      for (int ip = 0; ip < np; ++ip) {
        const double phi = (ip + 0.5) * 2 * kPi / np;
        const dvec3 w(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
        const dvec3 oc = x - c;
        const double b = glm::dot(oc, w), cc = glm::dot(oc, oc) - R * R;
        if (b * b - cc > 0.0 && -b > 0.0) blocked += std::cos(theta) * std::sin(theta);
      }
    }
    const double quadrature = 1.0 - blocked * ((kPi / 2) / nt) * (2 * kPi / np) / kPi;
    EXPECT_NEAR(quadrature, 1.0 - std::pow(R / L, 3.0), 2e-4) << "quadrature vs closed form, D=" << D;
    const AoEstimate e = ao.estimate(x, dvec3(0, 1, 0), 99);
    // A 512-segment sphere's silhouette is within 1 - cos(pi/512) of the true sphere.
    EXPECT_NEAR(e.visibility[0], quadrature, 4.0 * e.stderr[0] + 3e-4) << "D=" << D;
  }
}

// RMSE over the pixels against `reference`, at a fixed number of samples per pixel.
double rmse(const RayScene& rays, AoSampler sampler, int samples, const Image& reference) {
  AoSettings s;
  s.radii = {0.25};
  s.sampler = sampler;
  s.replicates = 2;
  s.minSamples = s.maxSamples = samples;
  s.targetStderr = 0.0;
  s.seed = 1234;
  const Image image = AmbientOcclusionIntegrator(rays, s).render().images[0];
  auto v = image.channel(aochannel::kVisibility);
  auto ref = reference.channel(aochannel::kVisibility);
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (std::isnan(v[i])) continue;
    sum += (double(v[i]) - ref[i]) * (double(v[i]) - ref[i]);
    ++n;
  }
  return std::sqrt(sum / n);
}

double slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sx += x[i];
    sy += y[i];
    sxx += x[i] * x[i];
    sxy += x[i] * y[i];
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

TEST(AoIntegrator, OwenSobolConvergesFasterThanRandom) {
  Scene scene = loadScene("suzanne");
  scene.resolution = {64, 36};
  EmbreeDevice device;
  RayScene rays(scene, device);
  AoSettings ref;
  ref.radii = {0.25};
  ref.replicates = 4;
  ref.minSamples = ref.maxSamples = 1 << 15;
  ref.targetStderr = 0.0;
  ref.seed = 999;  // independent of the runs it judges
  const Image reference = AmbientOcclusionIntegrator(rays, ref).render().images[0];

  std::vector<double> logN, logOwen, logRandom;
  double owen64 = 0, random64 = 0;
  for (int n = 16; n <= 1024; n *= 2) {
    const double eo = rmse(rays, AoSampler::OwenSobol, n, reference);
    const double er = rmse(rays, AoSampler::Random, n, reference);
    logN.push_back(std::log(n));
    logOwen.push_back(std::log(eo));
    logRandom.push_back(std::log(er));
    if (n == 64) owen64 = eo, random64 = er;
  }
  const double so = slope(logN, logOwen), sr = slope(logN, logRandom);
  std::cout << "[ measured ] log-log RMSE slope: random " << sr << ", owen-sobol " << so
            << "; RMSE at 64 spp: random " << random64 << ", owen-sobol " << owen64
            << " (ratio " << random64 / owen64 << ")\n";
  EXPECT_NEAR(sr, -0.5, 0.08);
  EXPECT_LT(so, -0.65);
  EXPECT_GT(random64 / owen64, 1.3);
}

TEST(AoIntegrator, StandardErrorIsHonest) {
  // Against the closed form on the corner: the fraction of pixels whose true error lies
  // within two reported standard errors. With 16 replicates the error over the estimated
  // sigma follows Student's t with 15 degrees of freedom: P(|t| < 2) = 0.936.
  Rendered r(floorWall(96, 54));
  AoSettings s;
  s.radii = {1.0};
  const Image image = AmbientOcclusionIntegrator(*r.rays, s).render().images[0];
  auto v = image.channel(aochannel::kVisibility);
  auto se = image.channel(aochannel::kStderr);
  int within = 0, counted = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (std::isnan(v[i])) continue;
    const double expected = wallVisibilityCosine(cornerDistance(r.gbuffer, i) / s.radii[0]);
    if (expected == 1.0) continue;  // exact either way: says nothing about the error bars
    ++counted;
    within += std::abs(v[i] - expected) <= 2.0 * se[i];
  }
  const double fraction = double(within) / counted;
  std::cout << "[ measured ] within 2 sigma: " << fraction << " of " << counted << " pixels\n";
  EXPECT_GT(counted, 500);
  EXPECT_GT(fraction, 0.90);
  EXPECT_LT(fraction, 0.98);
}

TEST(AoIntegrator, ManyRadiiFromOneTraceMatchSeparateTraces) {
  Scene scene = loadScene("cornell-box");
  scene.resolution = {40, 24};
  EmbreeDevice device;
  RayScene rays(scene, device);
  AoSettings many;
  many.radii = {0.1, 0.4, 1.5};
  many.minSamples = many.maxSamples = 128;
  many.targetStderr = 0.0;
  const AoResult all = AmbientOcclusionIntegrator(rays, many).render();
  for (std::size_t j = 0; j < many.radii.size(); ++j) {
    AoSettings one = many;
    one.radii = {many.radii[j]};
    const Image single = AmbientOcclusionIntegrator(rays, one).render().images[0];
    for (const char* c : {aochannel::kVisibility, aochannel::kStderr}) {
      auto a = all.images[j].channel(c);
      auto b = single.channel(c);
      for (std::size_t i = 0; i < a.size(); ++i) {
        if (std::isnan(a[i])) {
          ASSERT_TRUE(std::isnan(b[i]));
        } else {
          ASSERT_EQ(a[i], b[i]) << c << " radius " << many.radii[j] << " pixel " << i;
        }
      }
    }
  }
}

TEST(AoIntegrator, BitIdenticalAcrossThreadCounts) {
  Scene scene = loadScene("hard-cases");
  scene.resolution = {48, 27};
  EmbreeDevice device;
  RayScene rays(scene, device);
  AoSettings s;
  s.radii = {0.1, 2.0};
  s.maxSamples = 256;
  AoResult one, two;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = AmbientOcclusionIntegrator(rays, s).render();
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    two = AmbientOcclusionIntegrator(rays, s).render();
  }
  EXPECT_EQ(one.stats.rays, two.stats.rays);
  for (std::size_t j = 0; j < s.radii.size(); ++j) {
    for (const auto& c : one.images[j].channelNames()) {
      auto a = one.images[j].channel(c);
      auto b = two.images[j].channel(c);
      EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size_bytes()), 0) << c;
    }
  }
}

TEST(AoIntegrator, FarFromTheOriginFloorDoesNotShadowItself) {
  // 4 km out a float position is known to ~0.5 mm; without the scaled offset, rays would
  // hit the floor they start on and open floor would read as occluded.
  Scene scene = loadScene("hard-cases");
  scene.resolution = {96, 54};
  Rendered r(scene);
  AoSettings s;
  s.radii = {0.02};
  s.maxSamples = 64;
  const Image image = AmbientOcclusionIntegrator(*r.rays, s).render().images[0];
  auto v = image.channel(aochannel::kVisibility);
  auto id = r.gbuffer.channel(gbuffer::kObjectId);
  int floor = 0, shadowed = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (id[i] != 0.0f) continue;
    ++floor;
    shadowed += v[i] < 1.0f;
    EXPECT_TRUE(v[i] >= 0.0f && v[i] <= 1.0f);
  }
  EXPECT_GT(floor, 1000);
  EXPECT_LT(shadowed, floor / 50) << "open floor must see the sky";
}

TEST(AoSettings, BadValuesAreNamed) {
  AoSettings s;
  s.radii = {0.0};
  EXPECT_THROW(s.validate(), Error);
  s.radii = {1.0};
  s.replicates = 1;
  EXPECT_THROW(s.validate(), Error);
  s.replicates = 16;
  s.minSamples = 8;
  EXPECT_THROW(s.validate(), Error);
  s.minSamples = 64;
  s.targetStderr = -1;
  EXPECT_THROW(s.validate(), Error);
}

}  // namespace
}  // namespace fxt::ao_integrator_test
