// The built-in scene library (scenes/library/*.scene.json), and resolving what a user names on
// the command line: a built-in scene's name, a manifest path, or a bare glTF file.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "scenes/asset_path.h"
#include "scenes/scene.h"

namespace fxt {

// The library folder: $FXTRUTH_SCENE_DIR if set, else the one in the source tree.
std::filesystem::path builtinSceneDir();

struct BuiltinScene {
  std::string name;  // the manifest's file name without ".scene.json"
  std::filesystem::path manifest;
};

// Sorted by name.
std::vector<BuiltinScene> builtinScenes();

// "cornell-box" -> the built-in manifest; "x.scene.json" / "x.json" -> that manifest;
// "x.gltf" / "x.glb" -> loadGltfScene. Throws fxt::Error listing the built-in names when
// `nameOrPath` is neither a file nor a built-in scene. `options` apply to the loaders (assets
// outside the scene's folder).
Scene loadScene(const std::string& nameOrPath, const SceneLoadOptions& options = {});

}  // namespace fxt
