#include "scenes/manifest_loader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "scenes/scene_library.h"
#include "support/temp_dir.h"

namespace fxt::manifest_loader_test {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

// A valid manifest; tests replace one piece of it with something wrong.
std::string manifest(const std::string& resolution = "[64, 36]",
                     const std::string& effects = R"(["ao", "motion_blur"])",
                     const std::string& objectExtra = "", const std::string& topExtra = "") {
  return R"({
    "resolution": )" + resolution + R"(,
    "effects": )" + effects + R"(,
    "camera": {"position": [0, 1, 5], "look_at": [0, 0, 0]},
    "objects": [{"shape": "box", "size": [1, 1, 1])" + objectExtra + R"(}])" + topExtra + "\n}";
}

// Loads `text` from a file in a temp dir and returns the error message (or fails the test).
std::string errorOf(const std::string& text, const std::string& leaf = "bad.scene.json") {
  testing::TempDir dir;
  const auto path = dir.write(leaf, text);
  try {
    (void)loadManifest(path);
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an error for:\n" << text;
  return "";
}

TEST(Manifest, ValidManifestLoadsEverything) {
  testing::TempDir dir;
  const auto path = dir.write("ok.scene.json", manifest("[64, 36]", R"({"ao": {"radii": [0.1, 0.3]}})",
                                                        R"(, "motion": {"linear_velocity": [1, 0, 0]})"));
  const Scene scene = loadManifest(path);
  EXPECT_EQ(scene.name, "ok");
  EXPECT_EQ(scene.resolution, ivec2(64, 36));
  EXPECT_TRUE(scene.effects.ambientOcclusion);
  EXPECT_FALSE(scene.effects.motionBlur);
  EXPECT_EQ(scene.effects.aoRadii, (std::vector<double>{0.1, 0.3}));
  ASSERT_EQ(scene.instances.size(), 1u);
  EXPECT_EQ(scene.meshes[0].triangles.size(), 12u);
  EXPECT_TRUE(scene.hasMotion());
}

TEST(Manifest, MissingFileNamesIt) {
  try {
    (void)loadManifest("/nonexistent/where.scene.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("where.scene.json"));
  }
}

TEST(Manifest, MalformedJsonNamesTheFile) {
  EXPECT_THAT(errorOf("{\"resolution\": [64, 36],, }"),
              AllOf(HasSubstr("bad.scene.json"), HasSubstr("malformed JSON")));
}

TEST(Manifest, FieldOfTheWrongTypeNamesFileAndField) {
  EXPECT_THAT(errorOf(manifest(R"("big")")),
              AllOf(HasSubstr("bad.scene.json"), HasSubstr("resolution"), HasSubstr("two integers")));
  EXPECT_THAT(errorOf(manifest("[64, 36]", R"(["ao"])", R"(, "size": "large")")),
              AllOf(HasSubstr("bad.scene.json"), HasSubstr("objects[0].size"),
                    HasSubstr("got a string")));
}

TEST(Manifest, ZeroAndAbsurdResolutionsAreRejected) {
  EXPECT_THAT(errorOf(manifest("[0, 0]")), AllOf(HasSubstr("resolution"), HasSubstr("0x0")));
  EXPECT_THAT(errorOf(manifest("[100000, 10]")), HasSubstr("out of range"));
  EXPECT_THAT(errorOf(manifest("[-4, 10]")), HasSubstr("out of range"));
}

TEST(Manifest, UnknownEffectNameIsRejected) {
  EXPECT_THAT(errorOf(manifest("[64, 36]", R"(["ao", "bloom"])")),
              AllOf(HasSubstr("bad.scene.json"), HasSubstr("effects[1]"), HasSubstr("'bloom'")));
  EXPECT_THAT(errorOf(manifest("[64, 36]", R"({"ssr": {}})")), HasSubstr("'ssr'"));
}

TEST(Manifest, UnknownFieldsAreReportedNotIgnored) {
  EXPECT_THAT(errorOf(manifest("[64, 36]", R"(["ao"])", R"(, "colour": [1, 0, 0])")),
              AllOf(HasSubstr("objects[0]"), HasSubstr("'colour'")));
  EXPECT_THAT(errorOf(manifest("[64, 36]", R"(["ao"])", "", R"(, "exposure": 0.5)")),
              HasSubstr("'exposure'"));
}

TEST(Manifest, OutOfRangeValuesNameTheField) {
  EXPECT_THAT(errorOf(manifest("[64, 36]", R"({"ao": {"radii": [0.5, -1]}})")),
              AllOf(HasSubstr("effects.ao.radii"), HasSubstr("-1")));
  EXPECT_THAT(errorOf(manifest("[64, 36]", R"(["ao"])", "", R"(, "shutter": {"exposure": 7})")),
              HasSubstr("shutter.exposure"));
  EXPECT_THAT(errorOf(manifest("[64, 36]", R"(["ao"])", R"(, "material": {"base_color": [2, 0, 0]})")),
              HasSubstr("objects[0].material.base_color"));
  EXPECT_THAT(errorOf(manifest("[64, 36]", R"(["ao"])", R"(, "size": [1, 0, 1])")),
              HasSubstr("objects[0].size"));
}

TEST(Manifest, MissingRequiredFieldsAreNamed) {
  EXPECT_THAT(errorOf(R"({"effects": ["ao"], "objects": [{"shape": "box"}]})"),
              AllOf(HasSubstr("camera"), HasSubstr("required")));
  EXPECT_THAT(errorOf(manifest("[64, 36]", R"(["ao"])", R"(, "gltf": "x.gltf")")),
              HasSubstr("exactly one of 'shape' or 'gltf'"));
}

TEST(Manifest, AssetsResolveInsideTheManifestFolderOnly) {
  testing::TempDir dir;
  const auto path = dir.write(
      "scene/a.scene.json",
      R"({"effects": ["ao"], "camera": {"position": [0, 0, 5], "look_at": [0, 0, 0]},
          "objects": [{"gltf": "../outside.gltf"}]})");
  dir.write("outside.gltf", "{}");
  try {
    (void)loadManifest(path);
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("objects[0].gltf"), HasSubstr("outside the scene's folder")));
  }
}

TEST(Manifest, KeyframesMustIncrease) {
  EXPECT_THAT(
      errorOf(manifest("[64, 36]", R"(["ao"])",
                       R"(, "motion": {"keyframes": {"keys": [{"t": 0.5, "translation": [0, 0, 0]},
                                                            {"t": 0.2, "translation": [1, 0, 0]}]}})")),
      AllOf(HasSubstr("keys[1].t"), HasSubstr("must increase")));
}

TEST(Manifest, KeyframedMotionEvaluatesAtAnyTime) {
  const Scene scene = parseManifest(
      manifest("[64, 36]", R"(["motion_blur"])",
               R"(, "motion": {"keyframes": {"keys": [{"t": 0.0, "translation": [0, 0, 0]},
                                                     {"t": 1.0, "translation": [2, 0, 0], "rotation_deg": [0, 90, 0]}]}})"),
      "k.scene.json");
  const dmat4 m = scene.worldTransform(scene.instances[0].node, 0.25);
  EXPECT_NEAR(m[3][0], 0.5, 1e-12);
  EXPECT_TRUE(scene.hasMotion());
}

TEST(BuiltinScenes, AllLoadAndAskForEffects) {
  const auto scenes = builtinScenes();
  ASSERT_GE(scenes.size(), 5u);
  bool someAoOnly = false;
  for (const auto& entry : scenes) {
    SCOPED_TRACE(entry.name);
    const Scene scene = loadScene(entry.name);
    EXPECT_FALSE(scene.instances.empty());
    EXPECT_TRUE(scene.effects.ambientOcclusion || scene.effects.motionBlur);
    EXPECT_EQ(scene.effects.motionBlur, scene.hasMotion())
        << "a scene asks for motion blur exactly when something moves";
    someAoOnly = someAoOnly || !scene.effects.motionBlur;
  }
  EXPECT_TRUE(someAoOnly) << "the library needs a scene that asks only for AO";
  EXPECT_THROW((void)loadScene("no-such-scene"), Error);
}

}  // namespace
}  // namespace fxt::manifest_loader_test
