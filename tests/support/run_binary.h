// Runs the fxtruth binary as a user would, capturing stdout and stderr together. Its on-disk
// caches (the Vulkan pipeline cache) go inside the test's temp dir, never the user's home.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

#include "support/temp_dir.h"

namespace fxt::testing {

struct CommandResult {
  int exitCode = -1;
  std::string output;
};

// A shell command line; its exit code is -1 when it ended by a signal (an abort is a
// failure, not an exit code).
inline CommandResult runCommand(const std::string& commandLine) {
  CommandResult r;
  FILE* pipe = ::popen(commandLine.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  while (std::fgets(buf.data(), buf.size(), pipe)) r.output += buf.data();
  const int status = ::pclose(pipe);
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// `cwd`: the folder it runs in (empty: the test's own).
inline CommandResult runFxtruth(const TempDir& dir, const std::string& args,
                                const std::string& env = "", const std::filesystem::path& cwd = {}) {
  const std::string cd = cwd.empty() ? std::string() : "cd '" + cwd.string() + "' && ";
  return runCommand(cd + "XDG_CACHE_HOME=" + (dir / "xdg-cache").string() + " " + env + " " + FXTRUTH_BINARY + " " +
                    args + " 2>&1");
}

}  // namespace fxt::testing
