// The scene model every module shares: meshes and materials placed by a node hierarchy whose
// transforms move over the frame, a camera, the shutter, shading, and the effects the scene
// asks for. Loaders (manifest, glTF, procedural shapes) only fill this in.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/math.h"
#include "scenes/transform_track.h"

namespace fxt {

// Linear RGBA texels, row 0 at the top (v = 0 is the top row, as glTF's uv).
struct Texture {
  std::string name;
  int width = 0;
  int height = 0;
  std::vector<vec4> texels;

  // Bilinear lookup with repeat wrapping (the glTF sampler default).
  [[nodiscard]] vec4 sample(vec2 uv) const;
};

struct Material {
  std::string name;
  vec3 baseColorFactor{0.8f};  // linear RGB, [0, 1]
  int baseColorTexture = -1;   // index into Scene::textures, or -1
};

// A triangle mesh in its own object space. Positions are validated finite and triangles
// non-degenerate by the loaders (scenes/mesh_validation.h).
struct Mesh {
  std::string name;
  std::vector<vec3> positions;
  std::vector<vec2> uvs;  // empty, or one per position
  std::vector<uvec3> triangles;
  int material = 0;  // index into Scene::materials
};

struct Node {
  std::string name;
  int parent = -1;  // index into Scene::nodes, or -1 for a root
  TransformTrack track;
};

// A mesh placed at a node. The instance index is the G-buffer's object id.
struct Instance {
  std::string name;
  int mesh = 0;
  int node = 0;
};

// A pinhole camera looking down -z of its node's world transform, y up.
struct Camera {
  double fovYDegrees = 60.0;  // vertical field of view, (0, 180)
  double nearPlane = 0.05;    // meters, (0, far); used by depth-format emulation
  double farPlane = 1000.0;   // meters
  int node = -1;              // index into Scene::nodes
};

// The shutter is open over [center - exposure/2, center + exposure/2], in frames.
struct ShutterInterval {
  double center = 0.5;
  double exposure = 0.5;

  [[nodiscard]] double open() const { return center - 0.5 * exposure; }
  [[nodiscard]] double close() const { return center + 0.5 * exposure; }
};

// Deterministic shading of a surface point: base color * (ambient + strength * max(n.l, 0)),
// with no shadows, the same in the sharp frame and in motion-blur ground truth.
struct Lighting {
  double ambient = 1.0;             // [0, inf)
  dvec3 toLight{0.0, 1.0, 0.0};     // world-space direction towards the light, normalized
  double strength = 0.0;            // [0, inf)
};

enum class Effect { AmbientOcclusion, MotionBlur };

// Stable names used by manifests, the CLI and result tables.
const char* effectName(Effect effect);

struct EffectRequests {
  bool ambientOcclusion = false;
  bool motionBlur = false;
  std::vector<double> aoRadii{0.5};  // world units, each in (0, inf)

  [[nodiscard]] bool wants(Effect effect) const {
    return effect == Effect::AmbientOcclusion ? ambientOcclusion : motionBlur;
  }
};

struct Scene {
  std::string name;
  std::string description;
  std::filesystem::path source;  // the file it was loaded from (manifest or glTF)
  std::vector<std::filesystem::path> assetFiles;  // every file it read, for content hashing

  ivec2 resolution{640, 360};
  double framesPerSecond = 30.0;  // maps glTF animation seconds onto frame time t
  Camera camera;
  ShutterInterval shutter;
  Lighting lighting;
  vec3 background{0.0f};  // linear RGB of the sky (rays that hit nothing)
  EffectRequests effects;
  // What a loader decided that the file did not say (a camera framed automatically, motion
  // blur not asked for because nothing moves), for the logs and run.json.
  std::vector<std::string> notes;

  std::vector<Node> nodes;
  std::vector<Mesh> meshes;
  std::vector<Material> materials;
  std::vector<Texture> textures;
  std::vector<Instance> instances;

  int addNode(Node node);  // returns the new node's index

  // Object-to-world transform of `node` at frame time t (parents applied).
  [[nodiscard]] dmat4 worldTransform(int node, double t) const;
  // True when the node's world transform is the same at every t in [t0, t1].
  [[nodiscard]] bool nodeStaticWithin(int node, double t0, double t1) const;
  // True when only the translations along its chain move in [t0, t1]: the world transform's
  // linear part (rotation and scale) is then the same at every t.
  [[nodiscard]] bool nodeOnlyTranslatesWithin(int node, double t0, double t1) const;
  // True when anything visible or the camera moves while the shutter is open.
  [[nodiscard]] bool hasMotion() const;
  [[nodiscard]] double aspect() const {
    return static_cast<double>(resolution.x) / static_cast<double>(resolution.y);
  }
  [[nodiscard]] std::size_t triangleCount() const;
};

}  // namespace fxt
