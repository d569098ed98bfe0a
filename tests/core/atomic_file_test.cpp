// Atomic writes: the target appears whole or not at all, a failure at any step names the path
// and the system's reason and leaves nothing behind, and concurrent writers never share a
// temporary file. The full disk is a file-size limit (RLIMIT_FSIZE, SIGXFSZ ignored) in a
// child process, so write() fails with EFBIG without root or a small file system.
#include "core/atomic_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <atomic>
#include <csignal>
#include <functional>
#include <optional>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include "core/error.h"
#include "core/image_io.h"
#include "support/temp_dir.h"

namespace fxt::atomic_file_test {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string readAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every entry under `dir`, as paths relative to it.
std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(dir)) names.insert(fs::relative(e.path(), dir).string());
  return names;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(AtomicFile, WritesTheBytesAndLeavesOnlyTheTarget) {
  testing::TempDir dir;
  const fs::path target = dir / "a/b/summary.md";
  writeFileAtomically(target, "first\n");
  EXPECT_EQ(readAll(target), "first\n");
  writeFileAtomically(target, std::string(100000, 'x'));  // replaces, whole
  EXPECT_EQ(readAll(target), std::string(100000, 'x'));
  writeFileAtomically(target, "");
  EXPECT_EQ(fs::file_size(target), 0u);
  EXPECT_EQ(listing(dir.path()), (std::set<std::string>{"a", "a/b", "a/b/summary.md"}));
}

TEST(AtomicFile, AFailureNamesThePathAndTheReasonAndLeavesNothing) {
  testing::TempDir dir;
  // The parent is a file: the folder cannot be made.
  dir.write("file", "not a folder");
  const std::string noFolder = errorOf([&] { writeFileAtomically(dir / "file/out.csv", "x"); });
  EXPECT_THAT(noFolder, HasSubstr((dir / "file/out.csv").string()));
  EXPECT_THAT(noFolder, HasSubstr("Not a directory"));

  // The target is a folder: everything is written, then the rename fails (EISDIR), and the
  // temporary must go. (Root ignores permission bits, so an unwritable folder is no test here.)
  fs::create_directories(dir / "taken");
  const std::string isFolder = errorOf([&] { writeFileAtomically(dir / "taken", "x"); });
  EXPECT_THAT(isFolder, HasSubstr((dir / "taken").string()));
  EXPECT_THAT(isFolder, HasSubstr("Is a directory"));

  EXPECT_EQ(listing(dir.path()), (std::set<std::string>{"file", "taken"}));
}

TEST(AtomicFile, AnUncommittedWriteIsRemoved) {
  testing::TempDir dir;
  fs::path temp;
  {
    AtomicFileWrite file(dir / "out.exr");
    temp = file.tempPath();
    EXPECT_EQ(temp.parent_path(), dir.path());  // same folder: the rename cannot cross devices
    EXPECT_EQ(temp.extension(), ".tmp");
    std::ofstream(temp) << "half";
  }
  EXPECT_FALSE(fs::exists(temp));
  EXPECT_FALSE(fs::exists(dir / "out.exr"));
}

TEST(AtomicFile, TemporaryNamesAreUniqueAcrossThreadsAndCalls) {
  testing::TempDir dir;
  constexpr int kThreads = 8, kCalls = 500;
  std::vector<std::vector<std::string>> names(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < kCalls; ++i) names[t].push_back(uniqueTempPath(dir / "rows/k.json").string());
    });
  }
  for (auto& t : threads) t.join();
  std::set<std::string> all;
  for (const auto& n : names) all.insert(n.begin(), n.end());
  EXPECT_EQ(all.size(), std::size_t{kThreads * kCalls});
}

TEST(AtomicFile, ConcurrentWritersOfOneTargetLeaveOneWholeVersion) {
  testing::TempDir dir;
  const fs::path target = dir / "rows/same.json";
  constexpr int kThreads = 6, kWrites = 40;
  std::vector<std::thread> threads;
  std::atomic<int> failures{0};
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < kWrites; ++i) {
        try {
          // Different lengths, so a mix of two versions could not pass for either.
          writeFileAtomically(target, std::string(1000 + 100 * t, static_cast<char>('a' + t)));
        } catch (const std::exception&) {
          ++failures;
        }
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(failures.load(), 0);
  const std::string text = readAll(target);
  ASSERT_FALSE(text.empty());
  const int t = text[0] - 'a';
  EXPECT_EQ(text, std::string(1000 + 100 * t, static_cast<char>('a' + t)));
  EXPECT_EQ(listing(dir.path()), (std::set<std::string>{"rows", "rows/same.json"}));
}

// In a child process whose files may not grow past `bytes`, as a full disk would stop them:
// exits 0 when `write` threw an fxt::Error naming `target` and the system's reason.
[[noreturn]] void fullDiskChild(rlim_t bytes, const fs::path& target, const std::function<void()>& write) {
  std::signal(SIGXFSZ, SIG_IGN);  // write() then fails with EFBIG instead of killing us
  const rlimit limit{bytes, bytes};
  ::setrlimit(RLIMIT_FSIZE, &limit);
  std::string message = "no error";
  try {
    write();
  } catch (const Error& e) {
    message = e.what();
  }
  std::fprintf(stderr, "%s\n", message.c_str());
  const bool named = message.find(target.string()) != std::string::npos;
  std::_Exit(named && message.find("File too large") != std::string::npos ? 0 : 1);
}

// The death test's child re-runs the test from its start (the threadsafe style re-executes
// the binary, as forking a process with image-library threads is not safe), so the folder is
// the parent's, handed over through the environment.
constexpr const char* kSharedFolder = "FXTRUTH_TEST_FULL_DISK_FOLDER";

class SharedFolder {
 public:
  SharedFolder() {
    if (const char* inherited = std::getenv(kSharedFolder)) {
      path_ = inherited;
    } else {
      own_.emplace();
      path_ = own_->path();
      ::setenv(kSharedFolder, path_.c_str(), 1);
    }
  }
  ~SharedFolder() {
    if (own_) ::unsetenv(kSharedFolder);
  }
  SharedFolder(const SharedFolder&) = delete;
  SharedFolder& operator=(const SharedFolder&) = delete;
  [[nodiscard]] const fs::path& path() const { return path_; }

 private:
  std::optional<testing::TempDir> own_;
  fs::path path_;
};

void expectFullDiskError(rlim_t bytes, const fs::path& target, const std::function<void()>& write) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(fullDiskChild(bytes, target, write), ::testing::ExitedWithCode(0), "");
}

TEST(AtomicFile, AFullDiskIsAnErrorAndKeepsTheOldFile) {
  const SharedFolder shared;
  const fs::path& dir = shared.path();
  const fs::path target = dir / "summary.md";
  writeFileAtomically(target, "the old summary\n");
  expectFullDiskError(64 << 10, target, [&] { writeFileAtomically(target, std::string(1 << 20, 's')); });
  EXPECT_EQ(readAll(target), "the old summary\n");
  EXPECT_EQ(listing(dir), (std::set<std::string>{"summary.md"}));
}

Image noise(int side) {
  Image image(side, side);
  std::uint32_t state = 12345;  // incompressible: the file is about 4 bytes per pixel
  for (float& x : image.addChannel("ao.V")) {
    state = state * 1664525u + 1013904223u;
    x = static_cast<float>(state) / 4294967296.0f;
  }
  return image;
}

// Large files fail while pixels are written; small ones only when the last buffer is flushed
// at close, which OpenImageIO's own file writer does not check (such an EXR came out
// truncated and reported written).
TEST(AtomicFile, AFullDiskFailsAnExrWriteLargeOrSmallAndLeavesNothing) {
  const SharedFolder shared;
  const fs::path& dir = shared.path();
  const fs::path large = dir / "cache/ab/abcd.exr";
  const fs::path small = dir / "cache/cd/cdef.exr";
  expectFullDiskError(64 << 10, large, [&] { writeExr(noise(256), large); });
  expectFullDiskError(2 << 10, small, [&] { writeExr(noise(32), small); });
  expectFullDiskError(2 << 10, dir / "a.png", [&] { writePng(noise(32), {"ao.V"}, dir / "a.png"); });
  EXPECT_EQ(listing(dir), (std::set<std::string>{"cache", "cache/ab", "cache/cd"}));
  writeExr(noise(32), small);  // without the limit it writes, and reads back
  EXPECT_EQ(readExr(small).at("ao.V", 7, 9), noise(32).at("ao.V", 7, 9));
}

}  // namespace
}  // namespace fxt::atomic_file_test
