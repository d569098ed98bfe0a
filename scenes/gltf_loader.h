// glTF 2.0 (.gltf and .glb) into the scene model, through tinygltf: the node hierarchy, triangle
// meshes with any index type, base color factor and texture (decoded to linear), perspective
// cameras, and animation channels (translation/rotation/scale; linear and step) as node tracks.
#pragma once

#include <filesystem>
#include <vector>

#include "scenes/asset_path.h"
#include "scenes/mesh_validation.h"
#include "scenes/scene.h"

namespace fxt {

struct GltfImportOptions {
  DegenerateTriangles degenerateTriangles = DegenerateTriangles::Error;
  // glTF animation time (seconds) shown at frame time t = 0; key times become frames via
  // Scene::framesPerSecond: frames = (seconds - animationStartSeconds) * framesPerSecond.
  double animationStartSeconds = 0.0;
  int animation = 0;  // which glTF animation drives the nodes (-1: none)
  // Buffers and images must resolve inside this folder (empty: the glTF's own folder); a
  // manifest passes its own folder, the scene's.
  std::filesystem::path assetFolder;
  bool allowOutsideAssets = false;
};

struct GltfCamera {
  int node = -1;  // the Scene node that carries it
  double fovYDegrees = 60.0;
  double nearPlane = 0.05;
  double farPlane = 1000.0;  // glTF's infinite projection (no zfar) maps to this default
};

struct GltfImport {
  std::vector<int> rootNodes;  // Scene node indices of the glTF scene's roots
  std::vector<GltfCamera> cameras;
  std::size_t instances = 0;
};

// Appends the glTF's default scene (or scene 0) to `scene` under `parentNode` (-1: as roots).
// Every file read is appended to scene.assetFiles. Throws fxt::Error naming the file and the
// element (mesh, accessor, animation channel) for malformed, truncated or unsupported input,
// for a number out of range (scenes/scene_limits.h) and for a buffer or image URI outside the
// asset folder or not a regular file.
GltfImport importGltf(Scene& scene, const std::filesystem::path& file, int parentNode,
                      const GltfImportOptions& options = {});

// A whole scene from one glTF file: its first camera if it has one, otherwise a camera that
// frames the bounding box; both effects requested; 640x360. Its assets stay in its folder unless
// options allow otherwise; the composed scene is range-checked like a manifest's.
Scene loadGltfScene(const std::filesystem::path& file, const SceneLoadOptions& options = {});

}  // namespace fxt
