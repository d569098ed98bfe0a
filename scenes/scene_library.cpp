#include "scenes/scene_library.h"

#include <algorithm>
#include <cstdlib>

#include "core/error.h"
#include "scenes/gltf_loader.h"
#include "scenes/manifest_loader.h"
#include "scenes/stress_scene.h"

namespace fxt {

namespace fs = std::filesystem;

namespace {

constexpr const char* kManifestSuffix = ".scene.json";

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

}  // namespace

fs::path builtinSceneDir() {
  if (const char* dir = std::getenv("FXTRUTH_SCENE_DIR"); dir && *dir) return dir;
  return FXTRUTH_BUILTIN_SCENE_DIR;
}

std::vector<BuiltinScene> builtinScenes() {
  std::vector<BuiltinScene> scenes;
  const fs::path dir = builtinSceneDir();
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string leaf = entry.path().filename().string();
    if (entry.is_regular_file() && endsWith(leaf, kManifestSuffix)) {
      scenes.push_back({leaf.substr(0, leaf.size() - std::string(kManifestSuffix).size()), entry.path()});
    }
  }
  if (ec) throw makeError("{}: cannot list the built-in scenes: {}", dir.string(), ec.message());
  std::sort(scenes.begin(), scenes.end(),
            [](const BuiltinScene& a, const BuiltinScene& b) { return a.name < b.name; });
  return scenes;
}

Scene loadScene(const std::string& nameOrPath, const SceneLoadOptions& options) {
  const std::string ext = lower(fs::path(nameOrPath).extension().string());
  if (ext == ".gltf" || ext == ".glb") return loadGltfScene(nameOrPath, options);
  if (ext == ".json") return loadManifest(nameOrPath, options);
  if (isStressSceneName(nameOrPath)) return stressScene(nameOrPath);
  for (const auto& s : builtinScenes()) {
    if (s.name == nameOrPath) return loadManifest(s.manifest, options);
  }
  std::string names;
  for (const auto& s : builtinScenes()) names += (names.empty() ? "" : ", ") + s.name;
  throw makeError("'{}' is not a built-in scene ({}), a stress scene (stress-<family>...) nor a .scene.json, .gltf or .glb file",
                  nameOrPath, names);
}

}  // namespace fxt
