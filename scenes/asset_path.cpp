#include "scenes/asset_path.h"

#include <algorithm>

#include "core/error.h"

namespace fxt {

namespace fs = std::filesystem;

fs::path resolvedPath(const fs::path& path) {
  std::error_code ec;
  fs::path absolute = fs::absolute(path, ec);
  if (ec) return path.lexically_normal();
  fs::path resolved = fs::weakly_canonical(absolute, ec);
  return ec ? absolute.lexically_normal() : resolved;
}

bool isInsideFolder(const fs::path& path, const fs::path& folder) {
  const fs::path p = resolvedPath(path);
  fs::path f = resolvedPath(folder);
  // "dir/" iterates as "dir" then an empty element: drop it so it does not fail the match.
  if (!f.empty() && f.filename().empty()) f = f.parent_path();
  const auto [fi, pi] = std::mismatch(f.begin(), f.end(), p.begin(), p.end());
  return fi == f.end();
}

std::string fileKind(const fs::path& path) {
  std::error_code ec;
  const fs::file_status s = fs::status(path, ec);
  switch (s.type()) {
    case fs::file_type::regular:
      return "a regular file";
    case fs::file_type::directory:
      return "a directory";
    case fs::file_type::fifo:
      return "a FIFO (named pipe)";
    case fs::file_type::socket:
      return "a socket";
    case fs::file_type::block:
      return "a block device";
    case fs::file_type::character:
      return "a character device";
    case fs::file_type::not_found:
      return "nothing (file not found)";
    default:
      return ec ? "unreadable (" + ec.message() + ")" : "not a regular file";
  }
}

void requireRegularFile(const fs::path& path, const std::string& where) {
  std::error_code ec;
  if (fs::is_regular_file(path, ec)) return;
  const std::string kind = fileKind(path);
  if (kind.rfind("nothing", 0) == 0) throw makeError("{}: file not found: {}", where, path.string());
  throw makeError("{}: {} is {}, not a regular file", where, path.string(), kind);
}

std::string outsideFolderMessage(const std::string& relative, const fs::path& resolved,
                                 const fs::path& folder) {
  return fmt::format("'{}' resolves to {}, outside the scene's folder {} (asset paths stay inside "
                     "it unless fxtruth runs with --allow-outside-assets)",
                     relative, resolved.string(), folder.string());
}

fs::path confinedAsset(const fs::path& folder, const std::string& relative, const std::string& where,
                       const SceneLoadOptions& options) {
  if (relative.find('\0') != std::string::npos) {
    throw makeError("{}: the path contains a NUL character", where);
  }
  const fs::path path = resolvedPath(folder / relative);
  if (!options.allowOutsideAssets && !isInsideFolder(path, folder)) {
    throw makeError("{}: {}", where, outsideFolderMessage(relative, path, resolvedPath(folder)));
  }
  requireRegularFile(path, where);
  return path;
}

}  // namespace fxt
