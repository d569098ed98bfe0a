// Files that appear whole or not at all: every write goes to a temporary file beside the target
// with a name no other process or thread uses, is flushed and fsynced, then renamed over the
// target (and the folder fsynced). Many writers of one target need no lock: each rename swaps
// in a complete file, and a reader sees one complete version. A failure leaves nothing behind.
#pragma once

#include <filesystem>
#include <string_view>

namespace fxt {

// Writes `bytes` to `path` atomically (creating its folder). Throws fxt::Error naming the path
// and the system's reason (errno text) on any failure; the temporary file is removed then, and
// an existing `path` keeps its old content.
void writeFileAtomically(const std::filesystem::path& path, std::string_view bytes);

// A fresh temporary name in `target`'s folder: "<name>.<host>-<pid>-<thread>-<counter>-<random>.tmp".
// Unique per process, thread and call, so concurrent writers of one target never share one.
[[nodiscard]] std::filesystem::path uniqueTempPath(const std::filesystem::path& target);

// For writers that create the file themselves (OpenImageIO): write to tempPath(), then
// commit(). An uncommitted temporary is removed by the destructor, exceptions included.
class AtomicFileWrite {
 public:
  // Creates the target's folder; throws fxt::Error naming it when that fails.
  explicit AtomicFileWrite(std::filesystem::path target);
  ~AtomicFileWrite();
  AtomicFileWrite(const AtomicFileWrite&) = delete;
  AtomicFileWrite& operator=(const AtomicFileWrite&) = delete;

  [[nodiscard]] const std::filesystem::path& tempPath() const { return temp_; }
  [[nodiscard]] const std::filesystem::path& target() const { return target_; }

  // fsyncs the finished temporary, renames it over the target and fsyncs the folder. Throws
  // fxt::Error naming the target and the reason (the temporary is then removed).
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  bool committed_ = false;
};

}  // namespace fxt
