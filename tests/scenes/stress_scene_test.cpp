// Stress scenes as data: names that round-trip, parameters range-checked by name, every family
// loadable at both ends of every parameter (so its range fits the scene limits), the effects
// each asks for, the velocity family's speed as the G-buffer holds it, and a spec's family
// object expanded into one scene per combination with unique, file-safe plan ids.
#include "scenes/stress_scene.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "core/error.h"
#include "core/file_name.h"
#include "groundtruth/embree_device.h"
#include "groundtruth/gbuffer.h"
#include "pipeline/sweep_plan.h"
#include "scenes/scene_library.h"
#include "support/test_versions.h"

namespace fxt::stress_scene_test {
namespace {

using ::testing::HasSubstr;

std::string errorOf(const std::string& name) {
  try {
    (void)stressScene(name);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(StressScene, NamesRoundTripInParameterOrder) {
  StressPoint p;
  p.family = "slab";
  p.values = {{"gap_m", 0.001}, {"distance_m", 100000.0}, {"thickness_m", 1e-4}};
  const std::string name = stressSceneName(p);
  EXPECT_EQ(name, "stress-slab.distance_m=100000.gap_m=0.001.thickness_m=0.0001");
  const StressPoint back = parseStressName(name);
  EXPECT_EQ(back.family, "slab");
  EXPECT_EQ(back.values, p.values);
  EXPECT_EQ(back.value("near_far_ratio"), 2e5);  // not given: its fallback
  EXPECT_EQ(parseStressName("stress-velocity.speed_px=1e-06").values.at("speed_px"), 1e-6);
  EXPECT_EQ(parseStressName("stress-grazing").values.size(), 0u);
  EXPECT_TRUE(isStressSceneName(name));
  EXPECT_FALSE(isStressSceneName("cornell-box"));
  // Loaded by name like a built-in scene.
  EXPECT_EQ(loadScene(name).name, name);
}

TEST(StressScene, ParametersAreRangeCheckedByName) {
  EXPECT_THAT(errorOf("stress-slab.gap_m=20"), HasSubstr("gap_m = 20 must be in [0, 10]"));
  EXPECT_THAT(errorOf("stress-slab.thickness_m=0"), HasSubstr("thickness_m"));
  EXPECT_THAT(errorOf("stress-grazing.angle_deg=90"), HasSubstr("angle_deg = 90 must be in [0, 89.99]"));
  EXPECT_THAT(errorOf("stress-velocity.speed_px=-1"), HasSubstr("speed_px"));
  EXPECT_THAT(errorOf("stress-slab.distance_m=2e6"), HasSubstr("distance_m"));
  EXPECT_THAT(errorOf("stress-slab.near_far_ratio=1"), HasSubstr("near_far_ratio"));
  EXPECT_THAT(errorOf("stress-slab.exposure=1.5"), HasSubstr("exposure"));
  EXPECT_THAT(errorOf("stress-slab.width_px=1.5"), HasSubstr("width_px = 1.5 must be an integer"));
  EXPECT_THAT(errorOf("stress-slab.gap_m=abc"), HasSubstr("gap_m = 'abc' is not a number"));
  EXPECT_THAT(errorOf("stress-slab.gap_m=nan"), HasSubstr("gap_m"));
  EXPECT_THAT(errorOf("stress-slab.gap_m=inf"), HasSubstr("gap_m"));
  EXPECT_THAT(errorOf("stress-slab.gap_m=0.1.gap_m=0.2"), HasSubstr("gap_m is given twice"));
  EXPECT_THAT(errorOf("stress-slab.angle_deg=3"), HasSubstr("unknown parameter 'angle_deg' of stress family 'slab'"));
  EXPECT_THAT(errorOf("stress-slab.42"), HasSubstr("expected .<parameter>=<value>"));
  EXPECT_THAT(errorOf("stress-nothing"), HasSubstr("unknown stress family 'nothing' (coplanar, grazing, slab, velocity)"));
  // A speed the scene limits cannot hold (1e7 px in a 1e-3 frame exposure) is refused by them,
  // naming the field.
  EXPECT_THAT(errorOf("stress-velocity.exposure=0.001.speed_px=10000000"), HasSubstr("linear_velocity"));
}

TEST(StressScene, EveryFamilyLoadsAtBothEndsOfEveryParameter) {
  for (const StressFamily& family : stressFamilies()) {
    for (const StressParameter& p : family.parameters) {
      for (double v : {p.min, p.max, p.fallback}) {
        StressPoint point;
        point.family = family.name;
        point.values[p.name] = v;
        // The velocity family's top speed needs a long enough exposure to stay in the limits.
        if (family.name == "velocity" && p.name == "exposure" && v < 0.01) point.values["speed_px"] = 1.0;
        const std::string name = stressSceneName(point);
        SCOPED_TRACE(name);
        const Scene scene = stressScene(name);
        EXPECT_EQ(scene.effects.ambientOcclusion, family.ao);
        EXPECT_EQ(scene.effects.motionBlur, family.motionBlur);
        if (!family.motionBlur) {
          EXPECT_FALSE(scene.hasMotion());  // a static family gets no motion blur
        }
      }
    }
  }
  EXPECT_FALSE(stressScene("stress-velocity.speed_px=0").hasMotion());
  EXPECT_FALSE(stressScene("stress-velocity.exposure=0").hasMotion());
  EXPECT_TRUE(stressScene("stress-velocity.speed_px=1e-06").hasMotion());
}

TEST(StressScene, ResolutionComesFromTheNameOrTheSweep) {
  EXPECT_EQ(stressScene("stress-slab").resolution, ivec2(160, 90));
  EXPECT_EQ(stressScene("stress-slab", ivec2(33, 7)).resolution, ivec2(33, 7));
  EXPECT_EQ(stressScene("stress-slab.height_px=1.width_px=1", ivec2(33, 7)).resolution, ivec2(1, 1));
  EXPECT_EQ(stressScene("stress-slab.width_px=17", ivec2(33, 7)).resolution, ivec2(17, 7));
}

TEST(StressScene, DistanceMovesTheWholeRig) {
  const Scene near = stressScene("stress-coplanar");
  const Scene far = stressScene("stress-coplanar.distance_m=100000");
  const dvec3 a(near.worldTransform(near.camera.node, 0.5)[3]);
  const dvec3 b(far.worldTransform(far.camera.node, 0.5)[3]);
  EXPECT_NEAR(glm::length(b - a), 1e5, 1e-6);
  EXPECT_NEAR(b.y - a.y, 0.0, 1e-12);
}

TEST(StressScene, VelocityFamilyHoldsItsSpeedInPixels) {
  // The G-buffer's velocity at the box's center pixel is speed_px (half the displacement over
  // the exposure), whatever the exposure and the image height.
  EmbreeDevice device;
  for (const auto& [name, speed] : {std::pair{"stress-velocity.speed_px=0.5", 0.5},
                                    std::pair{"stress-velocity.exposure=0.25.speed_px=12", 12.0},
                                    std::pair{"stress-velocity.height_px=36.speed_px=3.width_px=48", 3.0}}) {
    SCOPED_TRACE(name);
    const Scene scene = stressScene(name, ivec2(64, 36));
    const RayScene rays(scene, device);
    const Image g = renderGBuffer(rays);
    const int cx = g.width() / 2, cy = g.height() / 2;
    EXPECT_NEAR(g.at(gbuffer::kVelocity[0], cx, cy), speed, 1e-4 * speed);
    EXPECT_NEAR(g.at(gbuffer::kVelocity[1], cx, cy), 0.0, 1e-6 * speed);
  }
}

using testing::someVersions;

TEST(StressAxes, ASpecFamilyExpandsIntoOneSceneEach) {
  const SweepSpec spec = parseSweepSpec(R"({
    "scenes": ["floor-wall", {"stress": "slab", "gap_m": [0.001, 0.1], "distance_m": [1, 1000]},
               {"stress": "velocity", "speed_px": 4}],
    "resolution": [24, 16],
    "ao": [{"tier": "dx11"}], "motion_blur": [{"tier": "dx11"}]})", "t.sweep.json");
  EXPECT_EQ(spec.scenes, (std::vector<std::string>{
                             "floor-wall", "stress-slab.distance_m=1.gap_m=0.001", "stress-slab.distance_m=1.gap_m=0.1",
                             "stress-slab.distance_m=1000.gap_m=0.001", "stress-slab.distance_m=1000.gap_m=0.1",
                             "stress-velocity.speed_px=4"}));
  const SweepPlan plan = buildPlan(spec, someVersions());
  std::set<std::string> ids;
  for (const auto& s : plan.scenes) {
    ids.insert(s.id);
    EXPECT_EQ(s.id, safeFileStem(s.id));
    EXPECT_EQ(s.scene.resolution, ivec2(24, 16));
  }
  EXPECT_EQ(ids.size(), plan.scenes.size());
  // The static slabs run AO only, the sliding box motion blur only.
  for (const auto& r : plan.rows) {
    const std::string& scene = plan.scenes[r.scene].scene.name;
    if (scene.rfind("stress-slab", 0) == 0) {
      EXPECT_EQ(r.effect, EffectKind::Ao);
    }
    if (scene.rfind("stress-velocity", 0) == 0) {
      EXPECT_EQ(r.effect, EffectKind::MotionBlur);
    }
  }
}

TEST(StressAxes, BadFamilyObjectsNameTheField) {
  const auto errorOfSpec = [](const std::string& scenes) -> std::string {
    try {
      (void)parseSweepSpec(R"({"scenes": )" + scenes + R"(, "ao": [{}]})", "t.sweep.json");
    } catch (const Error& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_THAT(errorOfSpec(R"([{"gap_m": [1]}])"), HasSubstr("t.sweep.json: scenes[0].stress"));
  EXPECT_THAT(errorOfSpec(R"([{"stress": "slab", "gap_m": [1, 20]}])"),
              HasSubstr("t.sweep.json: scenes[0]: slab: gap_m = 20 must be in [0, 10]"));
  EXPECT_THAT(errorOfSpec(R"([{"stress": "slab", "gap_m": "wide"}])"), HasSubstr("scenes[0].gap_m: expected a number"));
  EXPECT_THAT(errorOfSpec(R"([{"stress": "slab", "gap_m": []}])"), HasSubstr("scenes[0].gap_m: an empty list"));
  EXPECT_THAT(errorOfSpec(R"([{"stress": "bogus"}])"), HasSubstr("unknown stress family 'bogus'"));
  EXPECT_THAT(errorOfSpec(R"([{"stress": "slab", "gap": 1}])"), HasSubstr("unknown parameter 'gap'"));
  EXPECT_THAT(errorOfSpec(R"([3])"), HasSubstr("scenes[0]: expected a scene name or path, or a stress family object"));
}

TEST(StressAxes, TheSpecStatesItsBreakingPointLimits) {
  const auto parse = [](const std::string& stability) {
    return parseSweepSpec(R"({"scenes": ["stress-slab"], "ao": [{}], "stability": )" + stability + "}", "t.sweep.json");
  };
  const SweepSpec spec = parse(R"({"error_metric": "edges.rmse", "error_growth": 0.02, "format_cost": 0.001, "fp_max": 1e-4})");
  EXPECT_EQ(spec.stability.errorMetric, "edges.rmse");
  EXPECT_EQ(spec.stability.errorGrowth, 0.02);
  EXPECT_EQ(spec.stability.formatCost, 0.001);
  EXPECT_EQ(spec.stability.fpMax, 1e-4);
  EXPECT_EQ(parseSweepSpec(R"({"scenes": ["stress-slab"], "ao": [{}]})", "t.sweep.json").stability.errorGrowth, 0.05);
  EXPECT_THROW((void)parse(R"({"fp_max": -1})"), Error);
  EXPECT_THROW((void)parse(R"({"growth": 0.1})"), Error);
}

}  // namespace
}  // namespace fxt::stress_scene_test
