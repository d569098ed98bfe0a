// Scenes for tests written as manifest JSON, so each test states its setup in the same words
// a user would (and the manifest loader is exercised on the way).
#pragma once

#include <string>

#include "scenes/manifest_loader.h"

namespace fxt::testing {

inline Scene sceneFromJson(const std::string& json) {
  return parseManifest(json, "test.scene.json");
}

}  // namespace fxt::testing
