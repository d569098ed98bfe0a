#include "core/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <random>
#include <system_error>

#include <fmt/format.h>

#include "core/error.h"

namespace fxt {

namespace fs = std::filesystem;

namespace {

std::string reason(int error) { return std::system_category().message(error); }

// A random tag drawn once per process: with the pid it tells apart two hosts writing one
// network folder whose processes happen to share a pid.
std::uint32_t processTag() {
  static const std::uint32_t tag = [] {
    std::random_device device;
    return static_cast<std::uint32_t>(device());
  }();
  return tag;
}

// The host's name (file-safe, at most 32 characters): two hosts writing one network folder
// never share a temporary's name, whatever their pids and random tags.
const std::string& hostTag() {
  static const std::string tag = [] {
    std::array<char, 256> name{};
    if (::gethostname(name.data(), name.size() - 1) != 0) return std::string("host");
    std::string safe;
    for (const char* c = name.data(); *c && safe.size() < 32; ++c) {
      safe += std::isalnum(static_cast<unsigned char>(*c)) || *c == '-' ? *c : '_';
    }
    return safe.empty() ? std::string("host") : safe;
  }();
  return tag;
}

class FileDescriptor {
 public:
  explicit FileDescriptor(int fd) : fd_(fd) {}
  ~FileDescriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  [[nodiscard]] int get() const { return fd_; }
  // Closes now and returns close()'s errno (0 on success): a failed close can mean lost data.
  int close() {
    const int result = ::close(fd_);
    fd_ = -1;
    return result == 0 ? 0 : errno;
  }

 private:
  int fd_;
};

void syncFile(const fs::path& temp, const fs::path& target) {
  FileDescriptor fd(::open(temp.c_str(), O_RDONLY | O_CLOEXEC));
  if (fd.get() < 0) throw makeError("{}: cannot reopen the written file to sync it: {}", target.string(), reason(errno));
  if (::fsync(fd.get()) != 0) throw makeError("{}: fsync failed: {}", target.string(), reason(errno));
  if (const int e = fd.close()) throw makeError("{}: close failed: {}", target.string(), reason(e));
}

// The rename is durable only once the folder's entry is on disk too.
void syncFolder(const fs::path& target) {
  const fs::path folder = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  FileDescriptor fd(::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (fd.get() < 0) throw makeError("{}: cannot open its folder to sync it: {}", target.string(), reason(errno));
  // Some file systems cannot sync a folder (EINVAL); the rename itself has happened.
  if (::fsync(fd.get()) != 0 && errno != EINVAL) {
    throw makeError("{}: fsync of its folder failed: {}", target.string(), reason(errno));
  }
}

}  // namespace

fs::path uniqueTempPath(const fs::path& target) {
  static std::atomic<std::uint64_t> counter{0};
  // Keeps the temporary's name within NAME_MAX (255) for any target name that fits.
  std::string stem = target.filename().string();
  if (stem.size() > 200) stem.resize(200);
  const std::string leaf = fmt::format("{}.{}-{}-{}-{}-{:08x}.tmp", stem, hostTag(), ::getpid(), ::gettid(),
                                       counter.fetch_add(1, std::memory_order_relaxed), processTag());
  return target.parent_path() / leaf;
}

AtomicFileWrite::AtomicFileWrite(fs::path target) : target_(std::move(target)) {
  if (target_.filename().empty()) throw makeError("{}: not a file name", target_.string());
  if (!target_.parent_path().empty()) {
    std::error_code ec;
    fs::create_directories(target_.parent_path(), ec);
    if (ec) {
      throw makeError("{}: cannot create its folder {}: {}", target_.string(),
                      target_.parent_path().string(), ec.message());
    }
  }
  temp_ = uniqueTempPath(target_);
}

AtomicFileWrite::~AtomicFileWrite() {
  if (!committed_) ::unlink(temp_.c_str());  // ENOENT when the writer never created it: fine
}

void AtomicFileWrite::commit() {
  FXT_CHECK(!committed_);
  syncFile(temp_, target_);
  if (::rename(temp_.c_str(), target_.c_str()) != 0) {
    throw makeError("{}: cannot move the finished file into place: {}", target_.string(), reason(errno));
  }
  committed_ = true;
  syncFolder(target_);
}

void writeFileAtomically(const fs::path& path, std::string_view bytes) {
  AtomicFileWrite file(path);
  {
    FileDescriptor fd(::open(file.tempPath().c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666));
    if (fd.get() < 0) {
      throw makeError("{}: cannot create a temporary file in its folder: {}", path.string(), reason(errno));
    }
    std::size_t written = 0;
    while (written < bytes.size()) {
      const ssize_t n = ::write(fd.get(), bytes.data() + written, bytes.size() - written);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) {
        throw makeError("{}: write failed after {} of {} bytes: {}", path.string(), written, bytes.size(),
                        reason(errno));
      }
      written += static_cast<std::size_t>(n);
    }
    if (::fsync(fd.get()) != 0) throw makeError("{}: fsync failed: {}", path.string(), reason(errno));
    if (const int e = fd.close()) throw makeError("{}: close failed: {}", path.string(), reason(e));
  }
  file.commit();
}

}  // namespace fxt
