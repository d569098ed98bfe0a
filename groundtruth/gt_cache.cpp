#include "groundtruth/gt_cache.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <new>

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
  // Keys come from ContentHash; anything else could name a path outside the cache.
  FXT_CHECK_MSG(key.size() >= 2 && std::all_of(key.begin(), key.end(),
                                               [](char c) { return std::isalnum(static_cast<unsigned char>(c)); }),
                "'{}' is not a cache key", key);
  // Two-character fan-out keeps folders small when a sweep writes thousands of entries.
  return folder_ / key.substr(0, 2) / (key + ".exr");
}

std::string GroundTruthCache::entryChecksum(const Image& image) {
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
  // The header too (key, format, what the truth was made with), in key order.
  for (const auto& [name, value] : image.metadata()) {
    if (name != kChecksumField) h.text(name).text(value);
  }
  return h.hex();
}

GroundTruthCache::Checked GroundTruthCache::check(const std::string& key) const {
  const fs::path path = pathFor(key);
  Checked result;
  std::error_code ec;
  if (!fs::exists(path, ec)) return result;
  try {
    Image image = readExr(path);
    const auto& meta = image.metadata();
    auto storedFormat = meta.find(kFormatField);
    auto storedKey = meta.find(kKeyField);
    auto storedSum = meta.find(kChecksumField);
    if (storedFormat == meta.end() || storedFormat->second != kEntryFormat) {
      result.problem = fmt::format("its format is not {}", kEntryFormat);
    } else if (storedKey == meta.end() || storedKey->second != key) {
      result.problem = "its key does not match";
    } else if (storedSum == meta.end()) {
      result.problem = "it has no checksum";
    } else if (storedSum->second != entryChecksum(image)) {
      result.problem = "its pixels or header do not match their checksum";
    } else {
      result.value = std::move(image);
    }
  } catch (const std::bad_alloc&) {
    throw;  // out of memory says nothing about the entry
  } catch (const std::exception& e) {
    const std::string what = e.what(), prefix = path.string() + ": ";
    result.problem = what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what;  // named once
  }
  return result;
}

bool GroundTruthCache::contains(const std::string& key) const {
  const Checked entry = check(key);
  if (!entry.problem.empty()) {
    spdlog::warn("cache entry {} is damaged ({}): a run will recompute it", pathFor(key).string(),
                 entry.problem);
  }
  return entry.value.has_value();
}

std::optional<Image> GroundTruthCache::load(const std::string& key) const {
  return loadCheckedEntry<Image>(pathFor(key), "cache entry", [&] { return check(key); });
}

void GroundTruthCache::store(const std::string& key, Image image) const {
  image.metadata().erase(kChecksumField);
  image.metadata()[kFormatField] = kEntryFormat;
  image.metadata()[kKeyField] = key;
  image.metadata()[kChecksumField] = entryChecksum(image);
  writeExr(image, pathFor(key));
}

}  // namespace fxt
