// Scene manifests (*.scene.json): glTF files and procedural shapes placed with transforms and
// motion, the camera and its motion, the shutter, shading, and the effects the scene asks for
// with their defaults. The format is documented in docs/scene-format.md.
#pragma once

#include <filesystem>

#include "scenes/scene.h"

namespace fxt {

struct ManifestOptions {
  // Asset paths resolve inside the manifest's folder; true lets them point anywhere.
  bool allowAssetsOutsideManifestFolder = false;
};

// Throws fxt::Error naming the file and the field for every kind of bad input: missing file,
// malformed JSON, a field of the wrong type or out of range, an unknown field or effect name.
Scene loadManifest(const std::filesystem::path& file, const ManifestOptions& options = {});

// The same, from JSON text; `file` names it in messages and anchors relative asset paths.
Scene parseManifest(const std::string& text, const std::filesystem::path& file,
                    const ManifestOptions& options = {});

}  // namespace fxt
