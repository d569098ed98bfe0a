#include "pipeline/versions.h"

#include <fmt/format.h>
#include <glslang/build_info.h>

#include <algorithm>
#include <cstdlib>
#include <vector>

#include "core/content_hash.h"
#include "groundtruth/embree_device.h"

namespace fxt {

namespace fs = std::filesystem;

std::string folderHash(const fs::path& root) {
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (e.is_regular_file()) files.push_back(fs::relative(e.path(), root));
  }
  std::sort(files.begin(), files.end());
  ContentHash h;
  for (const auto& f : files) h.text(f.generic_string()).file(root / f);
  return h.hex().substr(0, 16);
}

Versions collectVersions(const std::string& device, const fs::path& shaderRoot) {
  Versions v;
  v.fxtruth = FXTRUTH_VERSION;
  // A test hook: another recorded version without another build, so the suite can show that a
  // new version recomputes every stored row (docs/testing.md). Unset in normal use.
  if (const char* tag = std::getenv("FXTRUTH_VERSION_TAG"); tag && *tag) v.fxtruth += std::string("+") + tag;
  v.embree = EmbreeDevice::version();
  v.glslang = fmt::format("{}.{}.{}", GLSLANG_VERSION_MAJOR, GLSLANG_VERSION_MINOR, GLSLANG_VERSION_PATCH);
  v.device = device;
  v.shadersHash = folderHash(shaderRoot);
  return v;
}

void Versions::addTo(ResultRow& row) const {
  row.set("version.fxtruth", fxtruth)
      .set("version.embree", embree)
      .set("version.glslang", glslang)
      .set("version.device", device)
      .set("version.shaders", shadersHash);
}

}  // namespace fxt
