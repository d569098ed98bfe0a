#include "groundtruth/gt_cache.h"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "core/content_hash.h"
#include "core/error.h"
#include "core/image_io.h"

namespace fxt {

namespace fs = std::filesystem;

GroundTruthCache::GroundTruthCache(fs::path folder) : folder_(std::move(folder)) {
  std::error_code ec;
  fs::create_directories(folder_, ec);
  if (ec) throw makeError("{}: cannot create the cache folder: {}", folder_.string(), ec.message());
}

fs::path GroundTruthCache::pathFor(const std::string& key) const {
  // Two-character fan-out keeps folders small when a sweep writes thousands of entries.
  return folder_ / key.substr(0, 2) / (key + ".exr");
}

bool GroundTruthCache::contains(const std::string& key) const { return fs::exists(pathFor(key)); }

std::string GroundTruthCache::pixelChecksum(const Image& image) {
  ContentHash h;
  h.value(image.width()).value(image.height());
  // Sorted: EXR files store channels in their own order.
  std::vector<std::string> names = image.channelNames();
  std::sort(names.begin(), names.end());
  for (const auto& name : names) {
    h.text(name);
    auto plane = image.channel(name);
    h.bytes(plane.data(), plane.size_bytes());
  }
  return h.hex();
}

std::optional<Image> GroundTruthCache::load(const std::string& key) const {
  const fs::path path = pathFor(key);
  if (!fs::exists(path)) return std::nullopt;
  std::string problem;
  try {
    Image image = readExr(path);
    const auto& meta = image.metadata();
    auto storedKey = meta.find("cache.key");
    auto storedSum = meta.find("cache.checksum");
    if (storedKey == meta.end() || storedKey->second != key) {
      problem = "its key does not match";
    } else if (storedSum == meta.end()) {
      problem = "it has no checksum";
    } else if (storedSum->second != pixelChecksum(image)) {
      problem = "its pixels do not match their checksum";
    } else {
      return image;
    }
  } catch (const Error& e) {
    problem = e.what();
  }
  spdlog::warn("cache entry {} is damaged ({}): recomputing", path.string(), problem);
  std::error_code ec;
  fs::remove(path, ec);
  return std::nullopt;
}

void GroundTruthCache::store(const std::string& key, Image image) const {
  image.metadata()["cache.key"] = key;
  image.metadata()["cache.checksum"] = pixelChecksum(image);
  writeExr(image, pathFor(key));
}

}  // namespace fxt
