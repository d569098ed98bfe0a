// Scene manifests (*.scene.json): glTF files and procedural shapes placed with transforms and
// motion, the camera and its motion, the shutter, shading, and the effects the scene asks for
// with their defaults. The format is documented in docs/scene-format.md.
#pragma once

#include <filesystem>

#include "scenes/asset_path.h"
#include "scenes/scene.h"

namespace fxt {

// Throws fxt::Error naming the file and the field for every kind of bad input: missing file or
// not a regular file, malformed JSON, a field of the wrong type or out of range (scenes/
// scene_limits.h, also for what the fields compose to), an unknown field or effect name, an
// asset path outside the manifest's folder (unless options allow it).
Scene loadManifest(const std::filesystem::path& file, const SceneLoadOptions& options = {});

// The same, from JSON text; `file` names it in messages and anchors relative asset paths.
Scene parseManifest(const std::string& text, const std::filesystem::path& file,
                    const SceneLoadOptions& options = {});

}  // namespace fxt
