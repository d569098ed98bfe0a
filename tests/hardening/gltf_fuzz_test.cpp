// A seeded fuzzer over a small glTF that uses most of what the loader reads (indexed triangles,
// texture coordinates, an embedded PNG texture, a node hierarchy with scales, a camera, an
// animation): its JSON is mutated like the manifests' (tests/hardening/json_mutator.h) and its
// binary buffer has bytes overwritten, as .gltf and .glb. Each mutant goes through
// loadGltfScene and a tiny G-buffer and may only succeed or throw fxt::Error.
#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <cstring>

#include "core/error.h"
#include "core/progress.h"
#include "groundtruth/gbuffer.h"
#include "hardening/json_mutator.h"
#include "scenes/gltf_loader.h"
#include "scenes/gltf_test_writer.h"
#include "support/temp_dir.h"

namespace fxt::gltf_fuzz_test {
namespace {

using nlohmann::json;
using testing::Dice;

constexpr std::uint64_t kSeed = 0x91f7f022ull;
constexpr int kMutants = 200;

testing::GltfWriter baseModel() {
  testing::GltfWriter w;
  // A unit quad of two triangles with uvs, textured.
  const int pos = w.addPositions({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0});
  const int uv = w.addData(std::vector<float>{0, 1, 1, 1, 1, 0, 0, 0}, testing::kFloat, "VEC2", 2);
  const int idx = w.addData(std::vector<std::uint16_t>{0, 1, 2, 0, 2, 3}, testing::kUnsignedShort,
                            "SCALAR", 1);
  const std::string png = testing::pngBytes(2, 2, {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255,
                                                   255, 255, 255, 255});
  const int image = w.addBufferView(png);
  w.doc["images"] = json::array({{{"bufferView", image}, {"mimeType", "image/png"}}});
  w.doc["textures"] = json::array({{{"source", 0}}});
  w.doc["materials"] = json::array(
      {{{"pbrMetallicRoughness",
         {{"baseColorFactor", {0.8, 0.8, 0.8, 1.0}}, {"baseColorTexture", {{"index", 0}}}}}}});
  w.addMesh("quad", {{"attributes", {{"POSITION", pos}, {"TEXCOORD_0", uv}}},
                     {"indices", idx},
                     {"material", 0}});
  // A parent with a scale, the mesh and a camera below it.
  const int child = w.addNode({{"mesh", 0}, {"translation", {0.1, 0.2, 0.0}},
                               {"rotation", {0.0, 0.0, 0.0, 1.0}}});
  w.doc["cameras"] = json::array(
      {{{"type", "perspective"}, {"perspective", {{"yfov", 0.8}, {"znear", 0.05}, {"zfar", 100}}}}});
  const int camera = w.addNode({{"camera", 0}, {"translation", {0.5, 0.5, 3.0}}});
  const int root = w.addNode({{"children", {child, camera}}, {"scale", {1.5, 1.5, 1.5}}});
  w.setScene({root});
  // The child slides over one second.
  const int times = w.addScalars({0.0f, 1.0f});
  const int values = w.addData(std::vector<float>{0, 0, 0, 0.5f, 0, 0}, testing::kFloat, "VEC3", 3);
  w.doc["animations"] = json::array(
      {{{"samplers", {{{"input", times}, {"output", values}, {"interpolation", "LINEAR"}}}},
        {"channels", {{{"sampler", 0}, {"target", {{"node", child}, {"path", "translation"}}}}}}}});
  return w;
}

TEST(GltfFuzz, EveryMutantLoadsOrFailsAsBadInput) {
  Progress::setQuiet(true);
  spdlog::set_level(spdlog::level::err);  // mutants warn a lot; only the outcome matters
  testing::TempDir dir;
  const testing::GltfWriter base = baseModel();
  {
    // The unmutated model loads: the mutants start from something valid.
    const Scene scene = loadGltfScene(base.writeGltf(dir / "base.gltf"));
    ASSERT_EQ(scene.instances.size(), 1u);
    ASSERT_EQ(scene.textures.size(), 1u);
  }
  Dice dice(kSeed);
  EmbreeDevice device;
  int loaded = 0;
  int rejected = 0;
  for (int i = 0; i < kMutants; ++i) {
    testing::GltfWriter w = base;
    const std::size_t edits = dice(3) == 0 ? 2 : 1;
    for (std::size_t e = 0; e < edits; ++e) {
      if (dice(4) == 0) {  // overwrite a few bytes of the binary buffer
        for (int k = 0; k < 4; ++k) w.bin[dice(w.bin.size())] = static_cast<char>(dice(256));
      } else {
        testing::mutate(w.doc, dice);
      }
    }
    const bool glb = dice(2) == 0;
    const auto file = dir / ("mutant" + std::to_string(i) + (glb ? ".glb" : ".gltf"));
    std::string what;
    try {
      if (glb) {
        w.writeGlb(file);
      } else {
        w.writeGltf(file);
      }
    } catch (const json::exception&) {
      continue;  // the mutation made the document unprintable (invalid UTF-8): nothing to load
    }
    try {
      Scene scene = loadGltfScene(file);
      scene.resolution = {8, 6};
      RayScene rays(scene, device);
      const Image g = renderGBuffer(rays);
      for (float v : g.channel("velocity.X")) ASSERT_TRUE(std::isfinite(v)) << "mutant " << i;
      ++loaded;
    } catch (const Error&) {
      ++rejected;
    } catch (const std::exception& e) {
      FAIL() << "mutant " << i << " (seed " << kSeed << "): not an fxt::Error: " << e.what()
             << "\n" << w.doc.dump().substr(0, 800);
    }
  }
  std::printf("glTF fuzz: %d mutants, %d loaded and rendered, %d rejected as bad input\n",
              kMutants, loaded, rejected);
  EXPECT_GT(loaded, kMutants / 20);
  EXPECT_GT(rejected, kMutants / 4);
}

}  // namespace
}  // namespace fxt::gltf_fuzz_test
