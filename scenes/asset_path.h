// Where a scene file may read from: every asset path, at any depth (a manifest's glTF, a glTF's
// buffers and images), resolves inside the scene's folder unless the user allows otherwise,
// and only regular files are opened (a FIFO or a device would block or never end).
#pragma once

#include <filesystem>
#include <string>

namespace fxt {

struct SceneLoadOptions {
  // Asset paths resolve inside the scene's folder (the manifest's, or a bare glTF's own);
  // true lets them point anywhere (CLI: --allow-outside-assets).
  bool allowOutsideAssets = false;
};

// `path` with symlinks resolved and "." / ".." removed, as far as it exists (weakly_canonical
// of the absolute path).
std::filesystem::path resolvedPath(const std::filesystem::path& path);

// True when `path` (resolved) lies inside `folder` (resolved), compared component by component
// (so "/a/bc" is not inside "/a/b").
bool isInsideFolder(const std::filesystem::path& path, const std::filesystem::path& folder);

// Resolves `relative` against `folder` and returns the resolved path. Throws fxt::Error naming
// `where` when it lies outside `folder` (unless allowed), does not exist, or is not a regular
// file.
std::filesystem::path confinedAsset(const std::filesystem::path& folder, const std::string& relative,
                                    const std::string& where, const SceneLoadOptions& options);

// The message for an asset outside the scene's folder, naming the option that allows it.
std::string outsideFolderMessage(const std::string& relative, const std::filesystem::path& resolved,
                                 const std::filesystem::path& folder);

// Throws fxt::Error naming `where` and what `path` is when it is not a regular file.
void requireRegularFile(const std::filesystem::path& path, const std::string& where);

// What is at `path`, in words: "a regular file", "a directory", "a FIFO (named pipe)", ...,
// or "nothing (file not found)".
std::string fileKind(const std::filesystem::path& path);

}  // namespace fxt
