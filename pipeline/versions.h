// Versions of everything that affects a number, recorded with every result: fxtruth, Embree,
// the Vulkan device and driver (Mesa/lavapipe here), glslang, and the hash of the shader files
// actually compiled.
#pragma once

#include <filesystem>
#include <string>

#include "pipeline/result_table.h"

namespace fxt {

struct Versions {
  std::string fxtruth;
  std::string embree;
  std::string glslang;
  std::string device;       // the Vulkan device with its driver ("llvmpipe ... Mesa 22.3.6 ...")
  std::string shadersHash;  // of every file under the shader folder, names included

  void addTo(ResultRow& row) const;
};

// `device` is the running device's description; `shaderRoot` the folder compiled from.
Versions collectVersions(const std::string& device, const std::filesystem::path& shaderRoot);

// The content hash of a folder's files (relative names and bytes, in sorted order).
std::string folderHash(const std::filesystem::path& root);

}  // namespace fxt
