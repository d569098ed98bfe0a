// The height-field reference: Embree against the occluder's boundary (the default) against
// the march it replaced, against a closed form where the screen sees the whole occluder, and
// against nothing to hit.
#include "groundtruth/heightfield_ao.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "groundtruth/gbuffer.h"
#include "scenes/scene_library.h"
#include "support/scene_json.h"

namespace fxt::heightfield_ao_test {
namespace {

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

AoSettings fixedBudget(std::vector<double> radii, int samples) {
  AoSettings s;
  s.radii = std::move(radii);
  s.minSamples = s.maxSamples = samples;
  s.targetStderr = 0.0;
  return s;
}

// Mean of (a - b) over the surface pixels of every radius.
double meanDifference(const AoResult& a, const AoResult& b) {
  double sum = 0.0;
  int n = 0;
  for (std::size_t j = 0; j < a.images.size(); ++j) {
    auto va = a.images[j].channel(aochannel::kVisibility), vb = b.images[j].channel(aochannel::kVisibility);
    for (std::size_t i = 0; i < va.size(); ++i) {
      if (std::isnan(va[i])) continue;
      sum += double(va[i]) - vb[i];
      ++n;
    }
  }
  return sum / n;
}

TEST(HeightFieldAo, MarchConvergesToTheMesh) {
  // The same directions (same seeds) through both: the difference is the march's alone. It
  // samples every 1/k pixel and misses passages behind a plane shorter than a step, so it
  // reads V high by about the step; the mesh finds every crossing (the limit k -> inf).
  Scene scene = loadScene("cornell-box");
  scene.resolution = {48, 27};
  const Rendered r(scene);
  const AoSettings s = fixedBudget({0.25, 0.5, 1.0}, 64);
  const AoResult mesh = HeightFieldAo(r.gbuffer, r.scene, s).render();
  double previous = 0.0;
  for (double k : {2.0, 8.0, 32.0}) {
    const AoResult march = HeightFieldAo(r.gbuffer, r.scene, s, HeightFieldAo::Method::March, k).render();
    const double d = meanDifference(march, mesh);
    std::cout << "[ measured ] march at " << k << " steps per pixel - mesh: mean V difference " << d << "\n";
    EXPECT_GE(d, -1e-4) << "the march never sees more than the mesh, but for rounding at the boundary";
    if (previous > 0.0) {
      EXPECT_LT(d, previous / 2.5) << "about linear in the step: 4x finer, 4x closer";
    }
    previous = d;
  }
}

// floor-wall's planes with the camera on the corner: for the pixels in the middle of the
// image every occluder within r is on screen, so the height field is the scene itself and its
// V the closed form.
TEST(HeightFieldAo, MeshMatchesTheClosedFormWhereTheScreenSeesTheOccluder) {
  const Rendered r(testing::sceneFromJson(R"({"resolution": [120, 120], "effects": ["ao"],
    "camera": {"position": [0, 1.3, 1.5], "look_at": [0, 0.42, 0.42], "fov_y_deg": 70, "near": 0.01, "far": 500},
    "objects": [{"name": "floor", "shape": "plane", "size": [400, 400]},
                {"name": "wall", "shape": "quad", "size": [400, 100], "transform": {"translation": [0, 50, 0]}}]})"));
  AoSettings s;
  s.radii = {0.3};
  s.targetStderr = 0.003;
  const Image image = HeightFieldAo(r.gbuffer, r.scene, s).render().images[0];
  auto v = image.channel(aochannel::kVisibility), se = image.channel(aochannel::kStderr);
  auto id = r.gbuffer.channel(gbuffer::kObjectId);
  double errorSum = 0.0, varianceSum = 0.0;
  int occluded = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    // The view is 1.2 wide at the corner: a third of it each side of the middle is on screen.
    if (std::isnan(v[i]) || std::abs(r.gbuffer.channel(gbuffer::kPosition[0])[i]) > 0.25) continue;
    const double d = id[i] == 0.0f ? r.gbuffer.channel(gbuffer::kPosition[2])[i] : r.gbuffer.channel(gbuffer::kPosition[1])[i];
    const double a = d / s.radii[0];
    const double expected = a >= 1.0 ? 1.0 : 1.0 - (std::acos(a) - a * std::sqrt(1.0 - a * a)) / kPi;
    if (expected == 1.0) {
      EXPECT_EQ(v[i], 1.0f) << "out of the wall's reach: nothing in the height field either";
      continue;
    }
    ++occluded;
    errorSum += v[i] - expected;
    varianceSum += double(se[i]) * se[i];
    EXPECT_NEAR(v[i], expected, 8.0 * se[i] + 1e-3) << "pixel " << i;
  }
  ASSERT_GT(occluded, 400);
  const double z = errorSum / std::sqrt(varianceSum);
  std::cout << "[ measured ] height field vs closed form over " << occluded << " pixels: z = " << z << "\n";
  EXPECT_LT(std::abs(z), 4.0);
}

TEST(HeightFieldAo, OpenPlaneUnderSkyIsOne) {
  // No occluder anywhere: rays leave the image, meet sky, or run over the plane's own
  // patches without going behind any; every V is exactly 1 with both methods.
  const Rendered r(testing::sceneFromJson(R"({"resolution": [40, 30], "effects": ["ao"],
    "camera": {"position": [0, 2, 3], "look_at": [0, 0, 0]},
    "objects": [{"shape": "plane", "size": [6, 6]}]})"));
  const AoSettings s = fixedBudget({0.5, 2.0}, 64);
  for (auto method : {HeightFieldAo::Method::Mesh, HeightFieldAo::Method::March}) {
    const AoResult result = HeightFieldAo(r.gbuffer, r.scene, s, method).render();
    for (const Image& image : result.images) {
      for (float v : image.channel(aochannel::kVisibility)) {
        if (!std::isnan(v)) {
          ASSERT_EQ(v, 1.0f);
        }
      }
    }
  }
}

}  // namespace
}  // namespace fxt::heightfield_ao_test
