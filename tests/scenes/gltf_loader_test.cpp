#include "scenes/gltf_loader.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <spdlog/sinks/ringbuffer_sink.h>
#include <spdlog/spdlog.h>

#include <array>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "scenes/gltf_test_writer.h"
#include "support/temp_dir.h"

namespace fxt::gltf_loader_test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::GltfWriter;
using testing::TempDir;
using testing::kFloat;
using testing::kUnsignedByte;
using testing::kUnsignedInt;
using testing::kUnsignedShort;

constexpr double kHalfSqrt2 = 0.70710678118654752;

// The message of the fxt::Error that `f` throws; a test failure if it throws nothing or
// something else (a crash-like exception is exactly what these tests guard against).
std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected fxt::Error, got another exception: " << e.what();
    return "<wrong exception>";
  }
  ADD_FAILURE() << "expected fxt::Error, nothing was thrown";
  return "<no exception>";
}

::testing::AssertionResult contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "\"" << text << "\" does not contain \"" << part << "\"";
}

// Routes spdlog's default logger into memory for the lifetime of the object.
class LogCapture {
 public:
  LogCapture()
      : sink_(std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(256)),
        previous_(spdlog::default_logger()) {
    spdlog::set_default_logger(std::make_shared<spdlog::logger>("capture", sink_));
  }
  ~LogCapture() { spdlog::set_default_logger(previous_); }
  LogCapture(const LogCapture&) = delete;
  LogCapture& operator=(const LogCapture&) = delete;

  [[nodiscard]] std::string text() const {
    std::string all;
    for (const auto& line : sink_->last_formatted()) all += line;
    return all;
  }

 private:
  std::shared_ptr<spdlog::sinks::ringbuffer_sink_mt> sink_;
  std::shared_ptr<spdlog::logger> previous_;
};

Scene importFile(const fs::path& file, const GltfImportOptions& options = {},
                 GltfImport* import = nullptr) {
  Scene scene;
  GltfImport result = importGltf(scene, file, -1, options);
  if (import) *import = result;
  return scene;
}

int nodeNamed(const Scene& scene, const std::string& name) {
  for (std::size_t i = 0; i < scene.nodes.size(); ++i) {
    if (scene.nodes[i].name == name) return static_cast<int>(i);
  }
  ADD_FAILURE() << "no node named " << name;
  return -1;
}

// `rowMajor` is the expected matrix as written on paper, row by row.
void expectMatrix(const dmat4& actual, const std::array<double, 16>& rowMajor, double tolerance) {
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      EXPECT_NEAR(actual[c][r], rowMajor[static_cast<std::size_t>(r * 4 + c)], tolerance)
          << "row " << r << " column " << c;
    }
  }
}

bool hasAssetFile(const Scene& scene, const fs::path& path) {
  for (const auto& f : scene.assetFiles) {
    if (fs::equivalent(f, path)) return true;
  }
  return false;
}

// ---------------------------------------------------------------------------------------------
// The real models of the scene library.

json readJson(const fs::path& path) {
  std::ifstream in(path);
  return json::parse(in);
}

// Width and height from the PNG's IHDR chunk (big-endian, at bytes 16 and 20).
ivec2 pngSize(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::array<unsigned char, 24> header{};
  in.read(reinterpret_cast<char*>(header.data()), header.size());
  auto be = [&](std::size_t at) {
    return static_cast<int>((header[at] << 24) | (header[at + 1] << 16) | (header[at + 2] << 8) |
                            header[at + 3]);
  };
  return {be(16), be(20)};
}

struct ModelExpectation {
  fs::path gltf;
  std::size_t triangles;
  fs::path bin;
  fs::path png;
};

void checkLibraryModel(const ModelExpectation& expected) {
  const json doc = readJson(expected.gltf);
  const json& primitive = doc["meshes"][0]["primitives"][0];
  const json& positions = doc["accessors"][primitive["attributes"]["POSITION"].get<int>()];
  const std::size_t indexCount = doc["accessors"][primitive["indices"].get<int>()]["count"];
  ASSERT_EQ(indexCount / 3, expected.triangles);

  GltfImport import;
  const Scene scene = importFile(expected.gltf, {}, &import);
  ASSERT_EQ(scene.meshes.size(), 1u);
  ASSERT_EQ(scene.instances.size(), 1u);
  EXPECT_EQ(import.instances, 1u);
  const Mesh& mesh = scene.meshes[0];
  EXPECT_EQ(mesh.triangles.size(), expected.triangles);
  EXPECT_EQ(scene.triangleCount(), expected.triangles);
  EXPECT_EQ(mesh.positions.size(), positions["count"].get<std::size_t>());
  EXPECT_EQ(mesh.uvs.size(), mesh.positions.size());

  vec3 lo(std::numeric_limits<float>::infinity());
  vec3 hi(-std::numeric_limits<float>::infinity());
  for (const vec3& p : mesh.positions) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  for (int c = 0; c < 3; ++c) {
    const double lc = positions["min"][static_cast<std::size_t>(c)];
    const double hc = positions["max"][static_cast<std::size_t>(c)];
    const double tolerance = 1e-5 * (hc - lc);
    EXPECT_NEAR(lo[c], lc, tolerance) << "axis " << c;
    EXPECT_NEAR(hi[c], hc, tolerance) << "axis " << c;
  }

  ASSERT_EQ(scene.materials.size(), 1u);
  const Material& material = scene.materials[static_cast<std::size_t>(mesh.material)];
  ASSERT_EQ(material.baseColorTexture, 0);
  ASSERT_EQ(scene.textures.size(), 1u);
  const Texture& texture = scene.textures[0];
  EXPECT_EQ(ivec2(texture.width, texture.height), pngSize(expected.png));
  ASSERT_EQ(texture.texels.size(),
            static_cast<std::size_t>(texture.width) * static_cast<std::size_t>(texture.height));
  bool allInRange = true;
  float sum = 0.0f;
  for (const vec4& t : texture.texels) {
    for (int c = 0; c < 4; ++c) allInRange = allInRange && t[c] >= 0.0f && t[c] <= 1.0f;
    sum += t.r + t.g + t.b;
  }
  EXPECT_TRUE(allInRange);
  EXPECT_GT(sum, 0.0f);  // not a black (undecoded) image

  EXPECT_TRUE(hasAssetFile(scene, expected.gltf));
  EXPECT_TRUE(hasAssetFile(scene, expected.bin));
  EXPECT_TRUE(hasAssetFile(scene, expected.png));
  EXPECT_EQ(scene.assetFiles.size(), 3u);
}

TEST(GltfLibraryModels, SuzanneLoads) {
  const fs::path dir = testing::sourceDir() / "scenes/library/assets/suzanne";
  checkLibraryModel(
      {dir / "Suzanne.gltf", 3936, dir / "Suzanne.bin", dir / "Suzanne_BaseColor.png"});
}

TEST(GltfLibraryModels, BoomBoxLoads) {
  const fs::path dir = testing::sourceDir() / "scenes/library/assets/boombox";
  checkLibraryModel(
      {dir / "BoomBox.gltf", 6036, dir / "BoomBox.bin", dir / "BoomBox_baseColor.png"});
}

TEST(GltfLibraryModels, BoomBoxNodeRotationReachesTheWorld) {
  // The BoomBox node is rotated 180 degrees about y: x and z flip sign.
  const fs::path file = testing::sourceDir() / "scenes/library/assets/boombox/BoomBox.gltf";
  const Scene scene = loadGltfScene(file);
  EXPECT_EQ(scene.name, "BoomBox");
  EXPECT_EQ(scene.source, file);
  const int node = scene.instances.at(0).node;
  expectMatrix(scene.worldTransform(node, 0.5),
               {-1, 0, 0, 0,  //
                0, 1, 0, 0,   //
                0, 0, -1, 0,  //
                0, 0, 0, 1},
               1e-12);
  // The library README says it is about 0.02 m across; the framing camera must not clip it.
  EXPECT_LT(scene.camera.nearPlane, 0.02);
  // The box is symmetric about the origin: its half diagonal is the length of the max corner.
  const double radius = glm::length(dvec3(0.009921154, 0.00977163, 0.0100762453));
  EXPECT_NEAR(scene.effects.aoRadii.at(0), 0.1 * radius, 1e-8);
}

// ---------------------------------------------------------------------------------------------
// Node hierarchy and animation.

// parent (translated, LINEAR translation channel)
//   child (translated, rotated 90 degrees about z, STEP scale channel)
//     grandchild (translated, LINEAR rotation channel about y: 0, 90, 180 degrees), a triangle
GltfWriter animatedHierarchy() {
  GltfWriter w;
  const int mesh = w.addTriangleMesh("Tri", {0, 0, 0, 1, 0, 0, 0, 1, 0});
  w.addNode({{"name", "parent"}, {"translation", {0, 0, -5}}, {"children", {1}}});
  w.addNode({{"name", "child"},
             {"translation", {0, 1, 0}},
             {"rotation", {0, 0, kHalfSqrt2, kHalfSqrt2}},
             {"children", {2}}});
  w.addNode({{"name", "grandchild"}, {"translation", {1, 0, 0}}, {"mesh", mesh}});
  w.setScene({0});
  const int t2 = w.addScalars({0.5f, 1.5f});
  const int t3 = w.addScalars({0.5f, 1.0f, 1.5f});
  const int translations = w.addData(std::vector<float>{0, 0, -5, 4, 0, -5}, kFloat, "VEC3", 3);
  const float h = static_cast<float>(kHalfSqrt2);
  const int rotations =
      w.addData(std::vector<float>{0, 0, 0, 1, 0, h, 0, h, 0, 1, 0, 0}, kFloat, "VEC4", 4);
  const int scales = w.addData(std::vector<float>{1, 1, 1, 2, 2, 2}, kFloat, "VEC3", 3);
  w.doc["animations"] = json::array({{
      {"name", "Move"},
      {"samplers",
       {{{"input", t2}, {"output", translations}, {"interpolation", "LINEAR"}},
        {{"input", t3}, {"output", rotations}},  // LINEAR is the default
        {{"input", t2}, {"output", scales}, {"interpolation", "STEP"}}}},
      {"channels",
       {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "translation"}}}},
        {{"sampler", 1}, {"target", {{"node", 2}, {"path", "rotation"}}}},
        {{"sampler", 2}, {"target", {{"node", 1}, {"path", "scale"}}}}}},
  }});
  return w;
}

TEST(GltfAnimation, HierarchyMatchesHandComputedTransforms) {
  TempDir dir;
  const fs::path file = animatedHierarchy().writeGltf(dir / "anim.gltf");
  Scene scene;
  scene.framesPerSecond = 2.0;
  GltfImportOptions options;
  options.animationStartSeconds = 0.5;  // key seconds 0.5, 1.0, 1.5 -> frames 0, 1, 2
  const GltfImport import = importGltf(scene, file, -1, options);
  ASSERT_EQ(scene.nodes.size(), 3u);
  ASSERT_EQ(import.rootNodes, std::vector<int>{0});
  // Parents before children.
  EXPECT_EQ(scene.nodes[0].name, "parent");
  EXPECT_EQ(scene.nodes[1].name, "child");
  EXPECT_EQ(scene.nodes[1].parent, 0);
  EXPECT_EQ(scene.nodes[2].name, "grandchild");
  EXPECT_EQ(scene.nodes[2].parent, 1);
  ASSERT_EQ(scene.instances.size(), 1u);
  EXPECT_EQ(scene.instances[0].name, "grandchild");
  const int g = scene.instances[0].node;
  ASSERT_EQ(g, 2);

  const double s = kHalfSqrt2;
  const double tol = 1e-6;  // keys are stored as floats
  // Before the first key, and exactly on it: first values (translation (0,0,-5), scale 1,
  // grandchild unrotated), so only the child's 90-degree turn about z remains.
  const std::array<double, 16> start = {0, -1, 0, 0,   //
                                        1, 0, 0, 2,    //
                                        0, 0, 1, -5,   //
                                        0, 0, 0, 1};
  for (double t : {-1.0, 0.0}) {
    SCOPED_TRACE(t);
    expectMatrix(scene.worldTransform(g, t), start, tol);
  }
  {
    SCOPED_TRACE("t = 0.5: parent at x = 1, grandchild at 45 degrees (slerp)");
    expectMatrix(scene.worldTransform(g, 0.5),
                 {0, -1, 0, 1,  //
                  s, 0, s, 2,   //
                  -s, 0, s, -5, //
                  0, 0, 0, 1},
                 tol);
  }
  {
    SCOPED_TRACE("t = 1: on the middle rotation key, 90 degrees");
    expectMatrix(scene.worldTransform(g, 1.0),
                 {0, -1, 0, 2,  //
                  0, 0, 1, 2,   //
                  -1, 0, 0, -5, //
                  0, 0, 0, 1},
                 tol);
  }
  {
    SCOPED_TRACE("t = 1.5: 135 degrees, the STEP scale still 1");
    expectMatrix(scene.worldTransform(g, 1.5),
                 {0, -1, 0, 3,    //
                  -s, 0, s, 2,    //
                  -s, 0, -s, -5,  //
                  0, 0, 0, 1},
                 tol);
  }
  // On the last key and after it: translation (4,0,-5), scale 2, grandchild at 180 degrees.
  const std::array<double, 16> end = {0, -2, 0, 4,   //
                                      -2, 0, 0, 3,   //
                                      0, 0, -2, -5,  //
                                      0, 0, 0, 1};
  for (double t : {2.0, 3.0}) {
    SCOPED_TRACE(t);
    expectMatrix(scene.worldTransform(g, t), end, tol);
  }
  // The parent alone: rest translation replaced by the channel, interpolated linearly.
  expectMatrix(scene.worldTransform(0, 0.25),
               {1, 0, 0, 0.5,  //
                0, 1, 0, 0,    //
                0, 0, 1, -5,   //
                0, 0, 0, 1},
               tol);
  EXPECT_TRUE(scene.hasMotion());
}

TEST(GltfAnimation, KeyTimesMapSecondsToFrames) {
  TempDir dir;
  const fs::path file = animatedHierarchy().writeGltf(dir / "anim.gltf");
  {
    Scene scene;
    scene.framesPerSecond = 2.0;
    GltfImportOptions options;
    options.animationStartSeconds = 0.5;
    importGltf(scene, file, -1, options);
    EXPECT_EQ(scene.nodes[0].track.translationKeys.times, (std::vector<double>{0.0, 2.0}));
    EXPECT_EQ(scene.nodes[1].track.scaleKeys.times, (std::vector<double>{0.0, 2.0}));
    EXPECT_EQ(scene.nodes[1].track.scaleKeys.interpolation, Interpolation::Step);
    EXPECT_EQ(scene.nodes[2].track.rotationKeys.times, (std::vector<double>{0.0, 1.0, 2.0}));
    EXPECT_EQ(scene.nodes[2].track.rotationKeys.interpolation, Interpolation::Linear);
    // The rest pose and reference time stay as the file and the defaults have them.
    EXPECT_EQ(scene.nodes[1].track.rest.translation, dvec3(0, 1, 0));
    EXPECT_EQ(scene.nodes[1].track.referenceTime, TransformTrack{}.referenceTime);
  }
  Scene scene;  // 30 frames per second, animation starting at 0 s
  importGltf(scene, file, -1);
  EXPECT_EQ(scene.nodes[0].track.translationKeys.times, (std::vector<double>{15.0, 45.0}));
  EXPECT_EQ(scene.nodes[2].track.rotationKeys.times, (std::vector<double>{15.0, 30.0, 45.0}));
  // 1 s into the animation is frame 30 here: the t = 1 pose of the test above.
  expectMatrix(scene.worldTransform(2, 30.0),
               {0, -1, 0, 2,  //
                0, 0, 1, 2,   //
                -1, 0, 0, -5, //
                0, 0, 0, 1},
               1e-6);
}

TEST(GltfAnimation, MinusOneSelectsNoAnimation) {
  TempDir dir;
  const fs::path file = animatedHierarchy().writeGltf(dir / "anim.gltf");
  GltfImportOptions options;
  options.animation = -1;
  const Scene scene = importFile(file, options);
  for (const Node& node : scene.nodes) {
    EXPECT_TRUE(node.track.translationKeys.empty());
    EXPECT_TRUE(node.track.rotationKeys.empty());
    EXPECT_TRUE(node.track.scaleKeys.empty());
  }
  EXPECT_FALSE(scene.hasMotion());
  // The rest pose: parent (0,0,-5), child (0,1,0) turned 90 degrees about z, grandchild (1,0,0).
  expectMatrix(scene.worldTransform(2, 0.5),
               {0, -1, 0, 0,  //
                1, 0, 0, 2,   //
                0, 0, 1, -5,  //
                0, 0, 0, 1},
               1e-12);
  options.animation = 1;
  EXPECT_TRUE(contains(errorOf([&] { importFile(file, options); }), "animation 1 requested"));
}

TEST(GltfAnimation, CubicSplineIsAClearError) {
  TempDir dir;
  GltfWriter w = animatedHierarchy();
  w.doc["animations"][0]["samplers"][1]["interpolation"] = "CUBICSPLINE";
  const fs::path file = w.writeGltf(dir / "cubic.gltf");
  const std::string message = errorOf([&] { importFile(file); });
  EXPECT_TRUE(contains(message, "cubic.gltf"));
  EXPECT_TRUE(contains(message, "animation 0 ('Move') channel 1"));
  EXPECT_TRUE(contains(message, "CUBICSPLINE"));
}

TEST(GltfAnimation, KeyTimesMustIncrease) {
  TempDir dir;
  GltfWriter w = animatedHierarchy();
  w.doc["animations"][0]["samplers"][1]["input"] = w.addScalars({0.5f, 1.0f, 1.0f});
  const fs::path file = w.writeGltf(dir / "times.gltf");
  const std::string message = errorOf([&] { importFile(file); });
  EXPECT_TRUE(contains(message, "times.gltf"));
  EXPECT_TRUE(contains(message, "channel 1"));
  EXPECT_TRUE(contains(message, "strictly increasing"));
}

TEST(GltfAnimation, WeightsChannelsWarnAndAreIgnored) {
  TempDir dir;
  GltfWriter w = animatedHierarchy();
  w.doc["animations"][0]["channels"].push_back(
      {{"sampler", 0}, {"target", {{"node", 2}, {"path", "weights"}}}});
  const fs::path file = w.writeGltf(dir / "weights.gltf");
  LogCapture log;
  const Scene scene = importFile(file);
  EXPECT_TRUE(contains(log.text(), "channel 3"));
  EXPECT_TRUE(contains(log.text(), "weights"));
  EXPECT_FALSE(scene.nodes[2].track.rotationKeys.empty());
}

TEST(GltfNodes, MatrixDecomposesIntoTrs) {
  TempDir dir;
  GltfWriter w;
  const int mesh = w.addTriangleMesh("Tri", {0, 0, 0, 1, 0, 0, 0, 1, 0});
  // T(1,2,3) * Rz(90) * S(2,3,4), column-major as glTF stores it.
  w.addNode({{"name", "m"},
             {"mesh", mesh},
             {"matrix", {0, 2, 0, 0, -3, 0, 0, 0, 0, 0, 4, 0, 1, 2, 3, 1}}});
  // A mirror is still a TRS, with a negative scale.
  w.addNode({{"name", "mirror"}, {"mesh", mesh}, {"matrix", {-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0,
                                                             0, 0, 0, 1}}});
  w.setScene({0, 1});
  const Scene scene = importFile(w.writeGltf(dir / "matrix.gltf"));
  const Trs& rest = scene.nodes[0].track.rest;
  EXPECT_NEAR(glm::length(rest.translation - dvec3(1, 2, 3)), 0.0, 1e-12);
  EXPECT_NEAR(glm::length(rest.scale - dvec3(2, 3, 4)), 0.0, 1e-12);
  EXPECT_NEAR(std::abs(glm::dot(rest.rotation, dquat(kHalfSqrt2, 0, 0, kHalfSqrt2))), 1.0, 1e-12);
  expectMatrix(scene.worldTransform(0, 0.5),
               {0, -3, 0, 1,  //
                2, 0, 0, 2,   //
                0, 0, 4, 3,   //
                0, 0, 0, 1},
               1e-12);
  expectMatrix(scene.worldTransform(1, 0.5),
               {-1, 0, 0, 0,  //
                0, 1, 0, 0,   //
                0, 0, 1, 0,   //
                0, 0, 0, 1},
               1e-12);
  // Two nodes share one glTF mesh: one fxt::Mesh, two instances named after the nodes.
  EXPECT_EQ(scene.meshes.size(), 1u);
  ASSERT_EQ(scene.instances.size(), 2u);
  EXPECT_EQ(scene.instances[0].name, "m");
  EXPECT_EQ(scene.instances[1].name, "mirror");
  EXPECT_EQ(scene.instances[1].mesh, scene.instances[0].mesh);
}

TEST(GltfNodes, ShearedMatrixIsRejected) {
  TempDir dir;
  GltfWriter w;
  w.addNode({{"name", "sheared"},
             {"matrix", {1, 0, 0, 0, 0.5, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}}});
  w.setScene({0});
  const fs::path file = w.writeGltf(dir / "shear.gltf");
  const std::string message = errorOf([&] { importFile(file); });
  EXPECT_TRUE(contains(message, "shear.gltf"));
  EXPECT_TRUE(contains(message, "'sheared'"));
  EXPECT_TRUE(contains(message, "shear"));
}

TEST(GltfNodes, WithoutScenesEveryRootIsImportedUnderTheParent) {
  TempDir dir;
  GltfWriter w;
  const int mesh = w.addTriangleMesh("Tri", {0, 0, 0, 1, 0, 0, 0, 1, 0});
  w.addNode({{"name", "a"}, {"children", {2}}});
  w.addNode({{"name", "b"}, {"mesh", mesh}});
  w.addNode({{"name", "a-child"}, {"mesh", mesh}});
  const fs::path file = w.writeGltf(dir / "noscene.gltf");
  Scene scene;
  Node holder;
  holder.name = "holder";
  holder.track.rest.translation = dvec3(0, 0, 7);
  const int parent = scene.addNode(holder);
  const GltfImport import = importGltf(scene, file, parent);
  ASSERT_EQ(scene.nodes.size(), 4u);
  ASSERT_EQ(import.rootNodes.size(), 2u);
  EXPECT_EQ(scene.nodes[static_cast<std::size_t>(import.rootNodes[0])].name, "a");
  EXPECT_EQ(scene.nodes[static_cast<std::size_t>(import.rootNodes[1])].name, "b");
  for (int root : import.rootNodes) {
    EXPECT_EQ(scene.nodes[static_cast<std::size_t>(root)].parent, parent);
  }
  EXPECT_EQ(scene.nodes[static_cast<std::size_t>(nodeNamed(scene, "a-child"))].parent,
            nodeNamed(scene, "a"));
  EXPECT_EQ(import.instances, 2u);
  EXPECT_EQ(scene.worldTransform(nodeNamed(scene, "b"), 0.5)[3], dvec4(0, 0, 7, 1));
}

TEST(GltfNodes, CycleIsRejected) {
  TempDir dir;
  GltfWriter w;
  w.addNode({{"name", "a"}, {"children", {1}}});
  w.addNode({{"name", "b"}, {"children", {0}}});
  w.setScene({0});
  const fs::path file = w.writeGltf(dir / "cycle.gltf");
  const std::string message = errorOf([&] { importFile(file); });
  EXPECT_TRUE(contains(message, "cycle.gltf"));
  EXPECT_TRUE(contains(message, "reached twice"));
}

// ---------------------------------------------------------------------------------------------
// Meshes and accessors.

const std::vector<float> kQuad = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
const std::vector<uvec3> kQuadTriangles = {{0, 1, 2}, {2, 1, 3}};

template <typename Index>
fs::path writeQuad(const TempDir& dir, const std::string& leaf, int componentType) {
  GltfWriter w;
  const std::vector<Index> indices = {0, 1, 2, 2, 1, 3};
  const int idx = w.addData(indices, componentType, "SCALAR", 1);
  const int pos = w.addPositions(kQuad);
  const int mesh = w.addMesh("Quad", {{"attributes", {{"POSITION", pos}}}, {"indices", idx}});
  w.addNode({{"name", "quad"}, {"mesh", mesh}});
  w.setScene({0});
  return w.writeGltf(dir / leaf);
}

TEST(GltfMeshes, EveryIndexComponentTypeGivesTheSameMesh) {
  TempDir dir;
  const Scene u8 = importFile(writeQuad<std::uint8_t>(dir, "u8.gltf", kUnsignedByte));
  const Scene u16 = importFile(writeQuad<std::uint16_t>(dir, "u16.gltf", kUnsignedShort));
  const Scene u32 = importFile(writeQuad<std::uint32_t>(dir, "u32.gltf", kUnsignedInt));
  for (const Scene* s : {&u8, &u16, &u32}) {
    ASSERT_EQ(s->meshes.size(), 1u);
    EXPECT_EQ(s->meshes[0].triangles, kQuadTriangles);
    ASSERT_EQ(s->meshes[0].positions.size(), 4u);
    for (std::size_t i = 0; i < 4; ++i) {
      EXPECT_EQ(s->meshes[0].positions[i], vec3(kQuad[3 * i], kQuad[3 * i + 1], kQuad[3 * i + 2]));
    }
    EXPECT_TRUE(s->meshes[0].uvs.empty());
  }

  // Without indices: sequential vertices, the same triangles corner by corner.
  GltfWriter w;
  std::vector<float> soup;
  for (const uvec3& t : kQuadTriangles) {
    for (int k = 0; k < 3; ++k) {
      for (int c = 0; c < 3; ++c) soup.push_back(kQuad[3 * t[k] + static_cast<unsigned>(c)]);
    }
  }
  const int mesh = w.addTriangleMesh("Soup", soup);
  w.addNode({{"name", "soup"}, {"mesh", mesh}});
  w.setScene({0});
  const Scene none = importFile(w.writeGltf(dir / "none.gltf"));
  const Mesh& m = none.meshes.at(0);
  ASSERT_EQ(m.triangles, (std::vector<uvec3>{{0, 1, 2}, {3, 4, 5}}));
  for (std::size_t t = 0; t < 2; ++t) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(m.positions[m.triangles[t][k]], u8.meshes[0].positions[kQuadTriangles[t][k]]);
    }
  }
}

TEST(GltfMeshes, HonorsOffsetsStridesAndNormalizedUvs) {
  TempDir dir;
  GltfWriter w;
  w.addBufferView(std::string(12, '\x7f'));  // junk first, so the next view starts at byte 12
  // Interleaved x, y, z, u, v (20-byte stride) after 8 junk bytes inside the view.
  std::vector<float> interleaved = {-1, -1};  // the junk
  const std::vector<std::array<float, 5>> vertices = {
      {0, 0, 0, 0.0f, 0.25f}, {2, 0, 0, 1.0f, 0.5f}, {0, 3, 0, 0.5f, 1.0f}};
  for (const auto& v : vertices) interleaved.insert(interleaved.end(), v.begin(), v.end());
  const int view = w.addBufferView(testing::bytesOf(interleaved), 20);
  const int pos = w.addAccessor(view, kFloat, "VEC3", 3, 8);
  const int uv = w.addAccessor(view, kFloat, "VEC2", 3, 20);
  // Indices at byte 2 of their view, behind one junk short.
  const int indexView = w.addBufferView(testing::bytesOf(std::vector<std::uint16_t>{9, 2, 0, 1}));
  const int idx = w.addAccessor(indexView, kUnsignedShort, "SCALAR", 3, 2);
  w.addMesh("Interleaved", {{"attributes", {{"POSITION", pos}, {"TEXCOORD_0", uv}}},
                            {"indices", idx}});
  // The same uvs as normalized bytes and shorts.
  const int posB = w.addPositions({0, 0, 0, 2, 0, 0, 0, 3, 0});
  const int uvB = w.addData(std::vector<std::uint8_t>{0, 255, 255, 51, 0, 0}, kUnsignedByte,
                            "VEC2", 2, true);
  w.addMesh("Bytes", {{"attributes", {{"POSITION", posB}, {"TEXCOORD_0", uvB}}}});
  const int uvS = w.addData(std::vector<std::uint16_t>{0, 65535, 65535, 13107, 0, 0},
                            kUnsignedShort, "VEC2", 2, true);
  w.addMesh("Shorts", {{"attributes", {{"POSITION", posB}, {"TEXCOORD_0", uvS}}}});
  w.addNode({{"name", "i"}, {"mesh", 0}});
  w.addNode({{"name", "b"}, {"mesh", 1}});
  w.addNode({{"name", "s"}, {"mesh", 2}});
  w.setScene({0, 1, 2});
  const Scene scene = importFile(w.writeGltf(dir / "strides.gltf"));
  ASSERT_EQ(scene.meshes.size(), 3u);
  const Mesh& m = scene.meshes[0];
  ASSERT_EQ(m.positions.size(), 3u);
  ASSERT_EQ(m.uvs.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(m.positions[i], vec3(vertices[i][0], vertices[i][1], vertices[i][2]));
    EXPECT_EQ(m.uvs[i], vec2(vertices[i][3], vertices[i][4]));
  }
  EXPECT_EQ(m.triangles, (std::vector<uvec3>{{2, 0, 1}}));
  for (const Mesh* n : {&scene.meshes[1], &scene.meshes[2]}) {
    ASSERT_EQ(n->uvs.size(), 3u);
    EXPECT_EQ(n->uvs[0], vec2(0.0f, 1.0f));
    EXPECT_NEAR(n->uvs[1].x, 1.0f, 1e-7);
    EXPECT_NEAR(n->uvs[1].y, 0.2f, 1e-7);
    EXPECT_EQ(n->uvs[2], vec2(0.0f, 0.0f));
  }
}

TEST(GltfMeshes, StripsAndFansBecomeTriangleLists) {
  TempDir dir;
  GltfWriter w;
  // Strip 0 1 2 3 4 4 5 6 7: two strips stitched by a repeated index.
  const int strip = w.addPositions(
      {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 5, 0, 0, 6, 0, 0, 5, 1, 0, 6, 1, 0});
  const int stitch = w.addData(std::vector<std::uint8_t>{0, 1, 2, 3, 3, 4, 4, 5, 6, 7},
                               kUnsignedByte, "SCALAR", 1);
  w.addMesh("Strip", {{"attributes", {{"POSITION", strip}}}, {"indices", stitch}, {"mode", 5}});
  const int fan = w.addPositions({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0});
  w.addMesh("Fan", {{"attributes", {{"POSITION", fan}}}, {"mode", 6}});
  w.addNode({{"name", "strip"}, {"mesh", 0}});
  w.addNode({{"name", "fan"}, {"mesh", 1}});
  w.setScene({0, 1});
  const Scene scene = importFile(w.writeGltf(dir / "strip.gltf"));
  ASSERT_EQ(scene.meshes.size(), 2u);
  // glTF 2.0 spec 3.7.2.1: strip triangle i = (i, i+1, i+2), odd ones as (i+1, i, i+2);
  // fan triangle i = (i+1, i+2, 0).
  EXPECT_EQ(scene.meshes[0].triangles,
            (std::vector<uvec3>{{0, 1, 2}, {2, 1, 3}, {4, 5, 6}, {6, 5, 7}}));
  EXPECT_EQ(scene.meshes[1].triangles, (std::vector<uvec3>{{1, 2, 0}, {2, 3, 0}}));
}

TEST(GltfMeshes, NonTriangleModesWarnAndAreSkipped) {
  TempDir dir;
  GltfWriter w;
  const int pos = w.addPositions({0, 0, 0, 1, 0, 0, 0, 1, 0});
  w.doc["meshes"] = json::array(
      {{{"name", "Mixed"},
        {"primitives",
         {{{"attributes", {{"POSITION", pos}}}, {"mode", 0}},
          {{"attributes", {{"POSITION", pos}}}, {"mode", 1}},
          {{"attributes", {{"POSITION", pos}}}}}}}});
  w.addNode({{"name", "n"}, {"mesh", 0}});
  w.setScene({0});
  LogCapture log;
  GltfImport import;
  const Scene scene = importFile(w.writeGltf(dir / "modes.gltf"), {}, &import);
  EXPECT_EQ(import.instances, 1u);
  ASSERT_EQ(scene.meshes.size(), 1u);
  EXPECT_EQ(scene.meshes[0].name, "Mixed[2]");
  EXPECT_TRUE(contains(log.text(), "mesh 'Mixed' primitive 0: mode POINTS"));
  EXPECT_TRUE(contains(log.text(), "mesh 'Mixed' primitive 1: mode LINES"));
}

// ---------------------------------------------------------------------------------------------
// .glb and bad input.

GltfWriter oneTriangle(const std::vector<float>& xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0},
                       const std::vector<std::uint16_t>& indices = {}) {
  GltfWriter w;
  const int mesh = w.addTriangleMesh("Broken", xyz, indices);
  w.addNode({{"name", "n"}, {"mesh", mesh}});
  w.setScene({0});
  return w;
}

TEST(GltfBinary, GlbLoadsAndTruncatedGlbIsAnError) {
  TempDir dir;
  const GltfWriter w = oneTriangle();
  const fs::path file = w.writeGlb(dir / "tri.glb");
  const Scene scene = importFile(file);
  ASSERT_EQ(scene.meshes.size(), 1u);
  EXPECT_EQ(scene.meshes[0].triangles, (std::vector<uvec3>{{0, 1, 2}}));
  EXPECT_EQ(scene.meshes[0].positions[1], vec3(1, 0, 0));
  EXPECT_EQ(scene.assetFiles, std::vector<fs::path>{file});

  // The extension decides the parser, case-insensitively.
  const fs::path upper = dir / "TRI.GLB";
  fs::copy_file(file, upper);
  EXPECT_EQ(importFile(upper).meshes.size(), 1u);

  const std::string bytes = w.glb();
  for (std::size_t length : {bytes.size() / 2, bytes.size() - 4, std::size_t{10}, std::size_t{0}}) {
    SCOPED_TRACE(length);
    const fs::path cut = dir / "cut.glb";
    testing::writeFile(cut, bytes.substr(0, length));
    const std::string message = errorOf([&] { importFile(cut); });
    EXPECT_TRUE(contains(message, "cut.glb"));
  }
}

TEST(GltfErrors, MalformedJson) {
  TempDir dir;
  const fs::path file = dir.write("bad.gltf", R"({"asset": {"version": "2.0"}, "nodes": [)");
  const std::string message = errorOf([&] { importFile(file); });
  EXPECT_TRUE(contains(message, "bad.gltf"));
  EXPECT_TRUE(contains(message, "cannot load glTF"));
}

TEST(GltfErrors, MissingFileAndWrongExtension) {
  TempDir dir;
  EXPECT_TRUE(contains(errorOf([&] { importFile(dir / "nope.gltf"); }), "nope.gltf"));
  EXPECT_TRUE(contains(errorOf([&] { loadGltfScene(dir / "nope.glb"); }), "nope.glb"));
  const fs::path obj = dir.write("model.obj", "v 0 0 0\n");
  const std::string message = errorOf([&] { importFile(obj); });
  EXPECT_TRUE(contains(message, "model.obj"));
  EXPECT_TRUE(contains(message, ".gltf or .glb"));
}

TEST(GltfErrors, MissingBuffer) {
  TempDir dir;
  GltfWriter w = oneTriangle();
  json doc = w.doc;
  doc["buffers"] = json::array({{{"byteLength", w.bin.size()}, {"uri", "gone.bin"}}});
  const fs::path file = dir.write("nobuf.gltf", doc.dump());
  const std::string message = errorOf([&] { importFile(file); });
  EXPECT_TRUE(contains(message, "nobuf.gltf"));
  EXPECT_TRUE(contains(message, "gone.bin"));
}

TEST(GltfErrors, ExternalBufferIsAnAssetFile) {
  TempDir dir;
  GltfWriter w = oneTriangle();
  json doc = w.doc;
  doc["buffers"] = json::array({{{"byteLength", w.bin.size()}, {"uri", "tri%20data.bin"}}});
  testing::writeFile(dir / "tri data.bin", w.bin);
  const fs::path file = dir.write("ext.gltf", doc.dump());
  const Scene scene = importFile(file);
  EXPECT_EQ(scene.assetFiles, (std::vector<fs::path>{file, dir / "tri data.bin"}));
}

TEST(GltfErrors, NanVertexNamesFileMeshAndVertex) {
  TempDir dir;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const fs::path file = oneTriangle({0, 0, 0, 1, nan, 0, 0, 1, 0}).writeGltf(dir / "nan.gltf");
  const std::string message = errorOf([&] { importFile(file); });
  EXPECT_TRUE(contains(message, "nan.gltf"));
  EXPECT_TRUE(contains(message, "mesh 'Broken' primitive 0"));
  EXPECT_TRUE(contains(message, "vertex 1"));
}

TEST(GltfErrors, ZeroAreaTriangleIsAnErrorOrDropped) {
  TempDir dir;
  // Triangle 1 is (0,0,0), (1,0,0), (2,0,0): collinear.
  const fs::path file = oneTriangle({0, 0, 0, 1, 0, 0, 0, 1, 0, 2, 0, 0}, {0, 1, 2, 0, 1, 3})
                            .writeGltf(dir / "flat.gltf");
  const std::string message = errorOf([&] { importFile(file); });
  EXPECT_TRUE(contains(message, "flat.gltf"));
  EXPECT_TRUE(contains(message, "mesh 'Broken' primitive 0"));
  EXPECT_TRUE(contains(message, "triangle 1"));

  GltfImportOptions drop;
  drop.degenerateTriangles = DegenerateTriangles::Drop;
  LogCapture log;
  const Scene scene = importFile(file, drop);
  EXPECT_EQ(scene.meshes.at(0).triangles, (std::vector<uvec3>{{0, 1, 2}}));
  EXPECT_TRUE(contains(log.text(), "dropped 1 zero-area triangles of 2"));
}

TEST(GltfErrors, IndexOutOfRange) {
  TempDir dir;
  const fs::path file =
      oneTriangle({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 5}).writeGltf(dir / "idx.gltf");
  const std::string message = errorOf([&] { importFile(file); });
  EXPECT_TRUE(contains(message, "idx.gltf"));
  EXPECT_TRUE(contains(message, "triangle 0"));
  EXPECT_TRUE(contains(message, "past the 3 vertices"));
}

TEST(GltfErrors, AccessorPastItsBufferNamesTheAccessor) {
  TempDir dir;
  {
    GltfWriter w = oneTriangle();
    w.doc["accessors"][0]["count"] = 1000;
    const std::string message = errorOf([&] { importFile(w.writeGltf(dir / "count.gltf")); });
    EXPECT_TRUE(contains(message, "count.gltf"));
    EXPECT_TRUE(contains(message, "accessor 0"));
    EXPECT_TRUE(contains(message, "runs past the end of bufferView 0"));
  }
  {
    GltfWriter w = oneTriangle();
    w.doc["accessors"][0]["byteOffset"] = 4;  // the last vertex now ends 4 bytes late
    const std::string message = errorOf([&] { importFile(w.writeGltf(dir / "offset.gltf")); });
    EXPECT_TRUE(contains(message, "accessor 0"));
    EXPECT_TRUE(contains(message, "POSITION"));
  }
  {
    GltfWriter w = oneTriangle();
    w.doc["bufferViews"][0]["byteLength"] = 4096;
    const std::string message = errorOf([&] { importFile(w.writeGltf(dir / "view.gltf")); });
    EXPECT_TRUE(contains(message, "view.gltf"));
    EXPECT_TRUE(contains(message, "buffer"));
  }
  {
    GltfWriter w = oneTriangle();
    w.doc["bufferViews"][0]["byteStride"] = 8;  // smaller than a VEC3 of floats
    const std::string message = errorOf([&] { importFile(w.writeGltf(dir / "stride.gltf")); });
    EXPECT_TRUE(contains(message, "stride.gltf"));
    EXPECT_TRUE(contains(message, "accessor 0"));
  }
}

TEST(GltfErrors, UnsupportedAccessorFormats) {
  TempDir dir;
  {
    GltfWriter w = oneTriangle();
    w.doc["accessors"][0]["type"] = "VEC2";
    const std::string message = errorOf([&] { importFile(w.writeGltf(dir / "vec2.gltf")); });
    EXPECT_TRUE(contains(message, "vec2.gltf: accessor 0 (mesh 'Broken' primitive 0 POSITION)"));
    EXPECT_TRUE(contains(message, "expected VEC3 of FLOAT, got VEC2 of FLOAT"));
  }
  {
    GltfWriter w = oneTriangle();
    w.doc["accessors"][0]["sparse"] = {
        {"count", 1},
        {"indices", {{"bufferView", 0}, {"componentType", kUnsignedShort}}},
        {"values", {{"bufferView", 0}}}};
    const std::string message = errorOf([&] { importFile(w.writeGltf(dir / "sparse.gltf")); });
    EXPECT_TRUE(contains(message, "sparse.gltf"));
    EXPECT_TRUE(contains(message, "sparse"));
  }
  {
    GltfWriter w = oneTriangle({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 2});
    w.doc["accessors"][1]["componentType"] = kFloat;
    w.doc["accessors"][1]["count"] = 1;
    const std::string message = errorOf([&] { importFile(w.writeGltf(dir / "fidx.gltf")); });
    EXPECT_TRUE(contains(message, "indices"));
    EXPECT_TRUE(contains(message, "got SCALAR of FLOAT"));
  }
}

// ---------------------------------------------------------------------------------------------
// Materials and textures.

GltfWriter texturedTriangles(const std::string& imageUri) {
  GltfWriter w;
  const int pos = w.addPositions({0, 0, 0, 1, 0, 0, 0, 1, 0});
  const int uv = w.addData(std::vector<float>{0, 0, 1, 0, 0, 1}, kFloat, "VEC2", 2);
  const json attributes = {{"POSITION", pos}, {"TEXCOORD_0", uv}};
  w.doc["meshes"] = json::array(
      {{{"name", "Two"},
        {"primitives",
         {{{"attributes", attributes}, {"material", 0}},
          {{"attributes", attributes}, {"material", 1}},
          {{"attributes", attributes}}}}}});
  w.doc["materials"] = json::array(
      {{{"name", "first"},
        {"pbrMetallicRoughness",
         {{"baseColorFactor", {0.2, 0.4, 0.6, 1.0}}, {"baseColorTexture", {{"index", 0}}}}}},
       {{"name", "second"}, {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 1}}}}}}});
  w.doc["images"] = json::array({{{"uri", imageUri}}});
  w.doc["textures"] = json::array({{{"source", 0}}, {{"source", 0}}});
  w.addNode({{"name", "n"}, {"mesh", 0}});
  w.setScene({0});
  return w;
}

TEST(GltfMaterials, TextureIsDecodedToLinearOncePerImage) {
  TempDir dir;
  // Row 0 (top): red, half-transparent green; row 1: transparent blue, sRGB grey 128.
  testing::writeFile(dir / "tex.png", testing::pngBytes(2, 2, {255, 0, 0, 255, 0, 255, 0, 128,  //
                                                               0, 0, 255, 0, 128, 128, 128, 255}));
  const fs::path file = texturedTriangles("tex.png").writeGltf(dir / "tex.gltf");
  const Scene scene = importFile(file);
  ASSERT_EQ(scene.textures.size(), 1u);  // two glTF textures, one image
  const Texture& t = scene.textures[0];
  ASSERT_EQ(t.width, 2);
  ASSERT_EQ(t.height, 2);
  ASSERT_EQ(t.texels.size(), 4u);
  EXPECT_EQ(t.texels[0], vec4(1, 0, 0, 1));
  EXPECT_EQ(t.texels[1].g, 1.0f);
  EXPECT_NEAR(t.texels[1].a, 128.0f / 255.0f, 1e-6);  // alpha stays linear
  EXPECT_EQ(t.texels[2], vec4(0, 0, 1, 0));
  // sRGB 128/255 is 0.2158605 linear (IEC 61966-2-1).
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(t.texels[3][c], 0.2158605f, 1e-5);
  EXPECT_EQ(t.texels[3].a, 1.0f);
  // glTF uv v = 0 is the top row: the top-left texel is red.
  EXPECT_NEAR(t.sample(vec2(0.25f, 0.25f)).r, 1.0f, 1e-6);
  EXPECT_NEAR(t.sample(vec2(0.25f, 0.75f)).b, 1.0f, 1e-6);

  ASSERT_EQ(scene.meshes.size(), 3u);
  const Material& first = scene.materials.at(static_cast<std::size_t>(scene.meshes[0].material));
  const Material& second = scene.materials.at(static_cast<std::size_t>(scene.meshes[1].material));
  const Material& none = scene.materials.at(static_cast<std::size_t>(scene.meshes[2].material));
  EXPECT_EQ(first.name, "first");
  EXPECT_EQ(first.baseColorFactor, vec3(0.2f, 0.4f, 0.6f));
  EXPECT_EQ(first.baseColorTexture, 0);
  EXPECT_EQ(second.baseColorFactor, vec3(1.0f));  // the glTF default
  EXPECT_EQ(second.baseColorTexture, 0);
  EXPECT_EQ(none.name, "default");
  EXPECT_EQ(none.baseColorTexture, -1);
  EXPECT_EQ(scene.materials.size(), 3u);
  EXPECT_EQ(scene.assetFiles, (std::vector<fs::path>{file, dir / "tex.png"}));
}

TEST(GltfMaterials, MissingTextureWarnsAndUsesTheFactor) {
  TempDir dir;
  const fs::path file = texturedTriangles("nothere.png").writeGltf(dir / "notex.gltf");
  LogCapture log;
  const Scene scene = importFile(file);
  EXPECT_TRUE(scene.textures.empty());
  const Material& first = scene.materials.at(static_cast<std::size_t>(scene.meshes.at(0).material));
  EXPECT_EQ(first.baseColorTexture, -1);
  EXPECT_EQ(first.baseColorFactor, vec3(0.2f, 0.4f, 0.6f));
  EXPECT_TRUE(contains(log.text(), "notex.gltf"));
  EXPECT_TRUE(contains(log.text(), "image 0 ('nothere.png') could not be loaded"));
  EXPECT_EQ(scene.assetFiles, std::vector<fs::path>{file});
}

// ---------------------------------------------------------------------------------------------
// Cameras and whole scenes.

TEST(GltfCameras, PerspectiveCameraNodesAreReportedAndUsed) {
  TempDir dir;
  GltfWriter w;
  const int mesh = w.addTriangleMesh("Tri", {0, 0, 0, 1, 0, 0, 0, 1, 0});
  w.addNode({{"name", "rig"}, {"translation", {0, 0, 10}}, {"children", {1}}});
  w.addNode({{"name", "cam"}, {"rotation", {0, kHalfSqrt2, 0, kHalfSqrt2}}, {"camera", 0}});
  w.addNode({{"name", "ortho"}, {"camera", 1}});
  w.addNode({{"name", "infinite"}, {"camera", 2}});
  w.addNode({{"name", "tri"}, {"mesh", mesh}});
  w.setScene({0, 2, 3, 4});
  w.doc["cameras"] = json::array(
      {{{"type", "perspective"},
        {"perspective", {{"yfov", 0.5}, {"znear", 0.1}, {"zfar", 50.0}, {"aspectRatio", 1.5}}}},
       {{"type", "orthographic"},
        {"orthographic", {{"xmag", 1.0}, {"ymag", 1.0}, {"znear", 0.1}, {"zfar", 10.0}}}},
       {{"type", "perspective"}, {"perspective", {{"yfov", 1.0}, {"znear", 0.2}}}}});
  const fs::path file = w.writeGltf(dir / "cams.gltf");

  LogCapture log;
  GltfImport import;
  const Scene scene = importFile(file, {}, &import);
  EXPECT_TRUE(contains(log.text(), "orthographic"));
  ASSERT_EQ(import.cameras.size(), 2u);
  const GltfCamera& c = import.cameras[0];
  EXPECT_EQ(c.node, nodeNamed(scene, "cam"));
  EXPECT_NEAR(c.fovYDegrees, 28.64788975654116, 1e-9);  // 0.5 rad
  EXPECT_EQ(c.nearPlane, 0.1);
  EXPECT_EQ(c.farPlane, 50.0);
  EXPECT_EQ(import.cameras[1].node, nodeNamed(scene, "infinite"));
  EXPECT_NEAR(import.cameras[1].fovYDegrees, 57.29577951308232, 1e-9);
  EXPECT_EQ(import.cameras[1].farPlane, GltfCamera{}.farPlane);
  // At (0, 0, 10), turned 90 degrees about y: it looks down -x.
  expectMatrix(scene.worldTransform(c.node, 0.5),
               {0, 0, 1, 0,   //
                0, 1, 0, 0,   //
                -1, 0, 0, 10, //
                0, 0, 0, 1},
               1e-12);

  const Scene loaded = loadGltfScene(file);
  EXPECT_EQ(loaded.camera.node, nodeNamed(loaded, "cam"));
  EXPECT_NEAR(loaded.camera.fovYDegrees, 28.64788975654116, 1e-9);
  EXPECT_EQ(loaded.camera.nearPlane, 0.1);
  EXPECT_EQ(loaded.camera.farPlane, 50.0);
  expectMatrix(loaded.worldTransform(loaded.camera.node, 0.5),
               {0, 0, 1, 0,   //
                0, 1, 0, 0,   //
                -1, 0, 0, 10, //
                0, 0, 0, 1},
               1e-12);
}

TEST(GltfScenes, FramingCameraSeesTheBoundingBox) {
  TempDir dir;
  GltfWriter w;
  // World box: x in [10, 12], y in [0, 1], z = -3 (the node moves the mesh back by 3).
  const int mesh = w.addTriangleMesh("Tri", {10, 0, 0, 12, 0, 0, 10, 1, 0});
  w.addNode({{"name", "tri"}, {"translation", {0, 0, -3}}, {"mesh", mesh}});
  w.setScene({0});
  const fs::path file = w.writeGltf(dir / "frame.gltf");
  const Scene scene = loadGltfScene(file);

  EXPECT_EQ(scene.name, "frame");
  EXPECT_EQ(scene.source, file);
  EXPECT_EQ(scene.resolution, ivec2(640, 360));
  EXPECT_TRUE(scene.effects.ambientOcclusion);
  // Nothing moves: no motion blur to measure; both decisions are reported.
  EXPECT_FALSE(scene.effects.motionBlur);
  ASSERT_EQ(scene.notes.size(), 2u);
  EXPECT_NE(scene.notes[0].find("framed automatically"), std::string::npos) << scene.notes[0];
  EXPECT_NE(scene.notes[1].find("motion blur not planned"), std::string::npos) << scene.notes[1];
  const double radius = 0.5 * std::sqrt(5.0);  // half the box diagonal
  ASSERT_EQ(scene.effects.aoRadii.size(), 1u);
  EXPECT_NEAR(scene.effects.aoRadii[0], 0.1 * radius, 1e-6);
  EXPECT_EQ(scene.lighting.ambient, 0.3);
  EXPECT_EQ(scene.lighting.strength, 0.7);
  EXPECT_NEAR(glm::length(scene.lighting.toLight - glm::normalize(dvec3(0.3, 1.0, 0.5))), 0.0,
              1e-12);
  EXPECT_EQ(scene.camera.fovYDegrees, 45.0);
  ASSERT_GE(scene.camera.node, 0);
  ASSERT_EQ(scene.instances.size(), 1u);
  // The glTF hangs under the scene's root node.
  EXPECT_EQ(scene.nodes[static_cast<std::size_t>(scene.instances[0].node)].parent, 0);
  EXPECT_EQ(scene.nodes[0].name, "frame");

  const dmat4 view = glm::inverse(scene.worldTransform(scene.camera.node, scene.shutter.center));
  const dvec3 center = dvec3(view * dvec4(11.0, 0.5, -3.0, 1.0));
  EXPECT_NEAR(center.x, 0.0, 1e-9);
  EXPECT_NEAR(center.y, 0.0, 1e-9);
  EXPECT_LT(center.z, 0.0);  // in front: the camera looks down -z
  const double tanHalf = std::tan(22.5 * kPi / 180.0);
  for (double x : {10.0, 12.0}) {
    for (double y : {0.0, 1.0}) {
      const dvec3 p = dvec3(view * dvec4(x, y, -3.0, 1.0));
      EXPECT_GT(-p.z, scene.camera.nearPlane);
      EXPECT_LT(-p.z, scene.camera.farPlane);
      EXPECT_LT(std::abs(p.y / p.z), tanHalf);
      EXPECT_LT(std::abs(p.x / p.z), tanHalf * scene.aspect());
    }
  }
}

TEST(GltfScenes, SceneWithoutTrianglesIsAnError) {
  TempDir dir;
  GltfWriter w;
  w.addNode({{"name", "empty"}});
  w.setScene({0});
  const fs::path file = w.writeGltf(dir / "empty.gltf");
  EXPECT_TRUE(contains(errorOf([&] { loadGltfScene(file); }), "empty.gltf"));
}

}  // namespace
}  // namespace fxt::gltf_loader_test
