// The content hash of a loaded scene: the exact bits of everything that can change a rendered
// or integrated value (geometry, materials, textures, motion, camera, shutter, shading,
// resolution). Files are covered through what they loaded into the model.
#pragma once

#include <string>

#include "scenes/scene.h"

namespace fxt {

std::string sceneContentHash(const Scene& scene);

}  // namespace fxt
