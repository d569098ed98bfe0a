// Parity: every AO pass on lavapipe against its float C++ twin, on G-buffers of the built-in
// scenes, for both tiers and for the options that change a pass's code (falloffs, normals from
// depth, octahedral normals, D24 / D32F / reversed z), at sizes that are odd, 1 x 1, one row,
// and whose mip levels are not powers of two.
//
// Each pass is compared from the same inputs (the twin recomputes a pass from what the GPU's
// previous pass wrote), so a difference is that pass's own. Tolerance: the same bits (+0 and -0
// counted equal), for every pass (docs/effects-ao.md, "Parity"). Every float operation in the
// shaders is `precise` and the twin is compiled with -ffp-contract=off, and the operations are
// the correctly rounded ones (+ - * / sqrt floor, compares, float<->int); every other number
// (spiral, rotations, blur weights, camera constants) is computed once in double on the host and
// handed to both as the same float. So both sides round identically, every tap reads the same
// texel and every threshold falls the same way.
#include <gtest/gtest.h>

#include <algorithm>
#include <tuple>

#include "ao_test_support.h"
#include "effects/ao/ao_effect.h"
#include "effects/ao/ao_twin.h"

namespace fxt::ao_parity_test {
namespace {

using testing::compareRegion;
using testing::lavapipe;

struct Size {
  int width;
  int height;
};

// 1x1: no neighbors, one mip level; 33x1: one row (derived normals have no vertical tangent);
// 7x5 and 97x53: odd sides, so mip levels 48x26, 24x13, 12x6, 6x3, 3x1 are neither powers of two
// nor even; 64x36: even.
constexpr Size kSizes[] = {{1, 1}, {33, 1}, {7, 5}, {64, 36}, {97, 53}};

struct Variant {
  const char* name;
  void (*apply)(AoEffectSettings&);
};

const Variant kVariants[] = {
    {"tier", [](AoEffectSettings&) {}},
    {"normals-from-depth", [](AoEffectSettings& s) { s.normalSource = NormalSource::Depth; }},
    {"oct8-d24", [](AoEffectSettings& s) {
       s.normalEncoding = NormalEncoding::Oct8;
       s.depthFormat = DepthFormat::D24;
     }},
    {"d32f-reversed-alchemy", [](AoEffectSettings& s) {
       s.depthFormat = DepthFormat::D32F;
       s.reversedZ = true;
       s.falloff = AoFalloff::Alchemy;
     }},
    {"d32f-sao-no-rotation", [](AoEffectSettings& s) {
       s.depthFormat = DepthFormat::D32F;
       s.falloff = AoFalloff::Sao;
       s.randomRotation = false;
     }},
};

class AoParity
    : public ::testing::TestWithParam<std::tuple<const char*, std::size_t, const char*>> {};

TEST_P(AoParity, EveryPassMatchesItsFloatTwinBitForBit) {
  const auto [tierName, variantIndex, scene] = GetParam();
  const Variant& variant = kVariants[variantIndex];
  AoEffectSettings settings = aoTier(tierName);
  variant.apply(settings);
  const AoEffect effect(lavapipe(), testing::builtinShaders(), settings);

  std::size_t occluded = 0;
  for (const Size size : kSizes) {
    SCOPED_TRACE(fmt::format("{} {} {} {}x{}", tierName, variant.name, scene, size.width, size.height));
    const AoEffectInputs in = testing::sceneAoInputs(scene, size.width, size.height);
    const AoEffectRun gpu = effect.run(in, {.keepIntermediates = true});
    const AoIntermediates& mid = *gpu.intermediates;
    const AoEffectTwin<float> twin(gpu.params);
    const auto& atlas = gpu.params.atlas;
    const auto& level0 = atlas.levels[0];

    const auto z = twin.cameraSpaceZPass(mid.stored.depth);
    const auto dz = compareRegion(mid.atlas, z, 1, 0, 0, level0.width, level0.height);
    EXPECT_EQ(dz.texels, 0u) << "camera-space z, first at " << dz.first;

    const auto n = twin.normalPass(mid.stored.normals, mid.atlas);
    const auto dn = compareRegion(mid.normals, n, 4);
    EXPECT_EQ(dn.texels, 0u) << "normals, first at " << dn.first;

    const auto mips = twin.depthMipPass(mid.atlas);
    for (std::size_t m = 1; m < atlas.levels.size(); ++m) {
      const MipRect& r = atlas.levels[m];
      const auto dm = compareRegion(mid.atlas, mips, 1, r.x, r.y, r.width, r.height);
      EXPECT_EQ(dm.texels, 0u) << "depth mip level " << m << ", first at " << dm.first;
    }

    const auto gathered = twin.gatherPass(mid.atlas, mid.normals);
    const auto dg = compareRegion(mid.gathered, gathered, 2);
    EXPECT_EQ(dg.texels, 0u) << "gather, first at " << dg.first << " (worst " << dg.worstUlps << " ulp)";

    ASSERT_GT(settings.blurRadius, 0);
    const auto blurredX = twin.blurPass(mid.gathered, BlurAxis::Horizontal);
    const auto dx = compareRegion(mid.blurredX, blurredX, 2);
    EXPECT_EQ(dx.texels, 0u) << "horizontal blur, first at " << dx.first;
    const auto blurred = twin.blurPass(mid.blurredX, BlurAxis::Vertical);
    const auto dy = compareRegion(mid.blurred, blurred, 2);
    EXPECT_EQ(dy.texels, 0u) << "vertical blur, first at " << dy.first;

    for (float v : gpu.visibility.texels) ASSERT_TRUE(v >= 0.0f && v <= 1.0f) << v;
    for (const auto& g : mid.gathered.texels) occluded += g.x < 1.0f;
  }
  // The comparison means something only if the gather found occlusion somewhere.
  EXPECT_GT(occluded, 20u);
}

INSTANTIATE_TEST_SUITE_P(
    BuiltinScenes, AoParity,
    ::testing::Combine(::testing::Values("current-gen", "dx11"),
                       ::testing::Range<std::size_t>(0, std::size(kVariants)),
                       ::testing::Values("cornell-box", "hard-cases")),
    [](const auto& param) {
      std::string name = fmt::format("{}_{}_{}", std::get<0>(param.param),
                                     kVariants[std::get<1>(param.param)].name, std::get<2>(param.param));
      std::replace(name.begin(), name.end(), '-', '_');
      return name;
    });

// The whole chain: the twin run from the stored inputs alone matches the GPU's final output, so
// nothing between the passes (barriers, the atlas layout, the read-back) differs either.
TEST(AoParityEndToEnd, TwinRunMatchesTheEffectOutput) {
  for (const char* tier : {"current-gen", "dx11"}) {
    for (const char* scene : {"suzanne", "floor-wall"}) {
      SCOPED_TRACE(fmt::format("{} {}", tier, scene));
      const AoEffect effect(lavapipe(), testing::builtinShaders(), aoTier(tier));
      const AoEffectInputs in = testing::sceneAoInputs(scene, 120, 68);
      const AoEffectRun gpu = effect.run(in);
      const auto twin = AoEffectTwin<float>(gpu.params).run(storeAoInputs(in, aoTier(tier)));
      const auto d = compareRegion(gpu.visibility, twin.visibility, 1);
      EXPECT_EQ(d.texels, 0u) << "first at " << d.first;
    }
  }
}

}  // namespace
}  // namespace fxt::ao_parity_test
