#include "effects/vulkan/pipeline_cache.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <vector>

#include "core/content_hash.h"
#include "core/error.h"
#include "effects/vulkan/vk_result.h"
#include "effects/vulkan/vk_struct.h"

namespace fxt::vk {

namespace {

std::string hex(const std::uint8_t* bytes, std::size_t n) {
  std::string out;
  for (std::size_t i = 0; i < n; ++i) out += fmt::format("{:02x}", bytes[i]);
  return out;
}

// The file: this magic line, the blob's size (8 bytes, little-endian as written), the blob's
// ContentHash (32 hex digits), then the blob as vkGetPipelineCacheData gave it. Drivers need not
// check what they are handed beyond its header (lavapipe ignores it all), so a truncated or
// corrupted file must never reach one.
constexpr std::string_view kMagic = "fxtruth pipeline cache 1\n";
constexpr std::size_t kHashDigits = 32;
constexpr std::size_t kPreamble = kMagic.size() + sizeof(std::uint64_t) + kHashDigits;

std::string blobHash(std::string_view blob) {
  return ContentHash().bytes(blob.data(), blob.size()).hex();
}

std::string envelope(std::string_view blob) {
  std::string out(kMagic);
  const std::uint64_t size = blob.size();
  out.append(reinterpret_cast<const char*>(&size), sizeof(size));
  out += blobHash(blob);
  out += blob;
  return out;
}

// The blob inside `file`, or why there is none.
struct Unwrapped {
  std::string blob;
  std::string problem;  // empty: the blob is intact
};

Unwrapped unwrap(const std::string& file) {
  if (file.size() < kPreamble || std::string_view(file).substr(0, kMagic.size()) != kMagic) {
    return {{}, "not an fxtruth pipeline cache"};
  }
  std::uint64_t size = 0;
  std::memcpy(&size, file.data() + kMagic.size(), sizeof(size));
  if (size != file.size() - kPreamble) {
    return {{}, fmt::format("holds {} bytes of the {} it says (truncated?)",
                            file.size() - kPreamble, size)};
  }
  Unwrapped out{file.substr(kPreamble), {}};
  if (blobHash(out.blob) != file.substr(kMagic.size() + sizeof(size), kHashDigits)) {
    return {{}, "checksum mismatch (corrupted)"};
  }
  return out;
}

// The header Vulkan defines for every cache blob (VkPipelineCacheHeaderVersionOne): a blob
// from another driver or device must not be handed to this one.
bool headerMatches(const std::string& blob, const VkPhysicalDeviceProperties& properties) {
  VkPipelineCacheHeaderVersionOne header{};
  if (blob.size() < sizeof(header)) return false;
  std::memcpy(&header, blob.data(), sizeof(header));
  return header.headerSize >= sizeof(header) && header.headerSize <= blob.size() &&
         header.headerVersion == VK_PIPELINE_CACHE_HEADER_VERSION_ONE &&
         header.vendorID == properties.vendorID && header.deviceID == properties.deviceID &&
         std::memcmp(header.pipelineCacheUUID, properties.pipelineCacheUUID, VK_UUID_SIZE) == 0;
}

// Writes `bytes` to `path` so that readers see the old file or the whole new one, never a part:
// a temporary file of a name no other writer uses (process id and a counter: test processes and
// threads share the cache folder), flushed to disk, then renamed over `path`. The same contract
// as core/atomic_file.h's writeFileAtomically, which is to replace this one.
void writeFileAtomically(const std::filesystem::path& path, std::string_view bytes) {
  static std::atomic<unsigned> counter{0};
  const auto temp = std::filesystem::path(
      fmt::format("{}.{}.{}.tmp", path.string(), ::getpid(), counter.fetch_add(1)));
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) throw makeError("{}: cannot create: {}", temp.string(), std::strerror(errno));
  const char* data = bytes.data();
  std::size_t left = bytes.size();
  bool ok = true;
  while (ok && left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0 && errno == EINTR) continue;
    ok = n > 0;
    if (ok) data += n, left -= static_cast<std::size_t>(n);
  }
  const int error = ok ? (::fsync(fd) == 0 ? 0 : errno) : errno;
  ::close(fd);
  std::error_code ec;
  if (error == 0) std::filesystem::rename(temp, path, ec);
  if (error != 0 || ec) {
    std::filesystem::remove(temp, ec);
    throw makeError("{}: cannot write: {}", path.string(),
                    error != 0 ? std::strerror(error) : ec.message());
  }
}

}  // namespace

std::filesystem::path defaultPipelineCacheDir() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) {
    return std::filesystem::path(xdg) / "fxtruth" / "vulkan";
  }
  if (const char* home = std::getenv("HOME"); home && *home) {
    return std::filesystem::path(home) / ".cache" / "fxtruth" / "vulkan";
  }
  return {};
}

PipelineCache::PipelineCache(VkDevice device, const VkPhysicalDeviceProperties& properties,
                             const std::filesystem::path& dir)
    : device_(device) {
  std::string blob;
  if (!dir.empty()) {
    file_ = dir / fmt::format("pipelines-{:04x}-{:04x}-{}.bin", properties.vendorID,
                              properties.deviceID, hex(properties.pipelineCacheUUID, VK_UUID_SIZE));
    blob = load(properties);
  }
  auto info = vkStruct<VkPipelineCacheCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO);
  info.initialDataSize = blob.size();
  info.pInitialData = blob.empty() ? nullptr : blob.data();
  VkPipelineCache cache = VK_NULL_HANDLE;
  FXT_VK_CHECK(vkCreatePipelineCache(device, &info, nullptr, &cache));
  cache_ = UniquePipelineCache(device, cache);
  loadedBytes_ = blob.size();
}

std::string PipelineCache::load(const VkPhysicalDeviceProperties& properties) {
  std::error_code ec;
  const auto status = std::filesystem::status(file_, ec);
  if (status.type() == std::filesystem::file_type::not_found) return {};
  if (ec || status.type() != std::filesystem::file_type::regular) {
    // Replacing it would fail too (or remove something that is not ours): no cache on disk.
    spdlog::warn("pipeline cache {}: not a regular file; running without the on-disk cache",
                 file_.string());
    file_.clear();
    return {};
  }
  std::string file;
  try {
    std::ifstream in(file_, std::ios::binary);
    if (!in) throw std::runtime_error(std::strerror(errno));
    file.assign(std::istreambuf_iterator<char>(in), {});
  } catch (const std::exception& e) {  // libstdc++'s filebuf throws on a read error
    spdlog::warn("pipeline cache {}: cannot read it ({}); starting an empty cache", file_.string(),
                 e.what());
    return {};
  }
  Unwrapped unwrapped = unwrap(file);
  if (!unwrapped.problem.empty()) {
    spdlog::debug("pipeline cache {}: {}; starting empty", file_.string(), unwrapped.problem);
    return {};
  }
  if (!headerMatches(unwrapped.blob, properties)) {
    spdlog::debug("pipeline cache {}: header does not match this device; starting empty",
                  file_.string());
    return {};
  }
  return std::move(unwrapped.blob);
}

PipelineCache::~PipelineCache() {
  try {
    save();
  } catch (const std::exception& e) {
    spdlog::warn("pipeline cache not saved: {}", e.what());
  }
}

void PipelineCache::save() const {
  if (file_.empty()) return;
  std::size_t size = 0;
  FXT_VK_CHECK(vkGetPipelineCacheData(device_, cache_.get(), &size, nullptr));
  std::string blob(size, '\0');
  FXT_VK_CHECK(vkGetPipelineCacheData(device_, cache_.get(), &size, blob.data()));
  blob.resize(size);
  std::error_code ec;
  std::filesystem::create_directories(file_.parent_path(), ec);
  if (ec)
    throw makeError("{}: cannot create the folder: {}", file_.parent_path().string(), ec.message());
  writeFileAtomically(file_, envelope(blob));
}

}  // namespace fxt::vk
