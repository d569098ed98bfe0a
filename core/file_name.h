// Names are never paths: a scene's name (from a manifest, a glTF file name, a CLI argument) turns
// into one file-name stem inside the output folder, whatever bytes it holds.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace fxt {

// Longest stem safeFileStem returns: room for suffixes like ".ao-heightfield.r0.25.exr"
// within the 255 bytes most file systems allow per name.
inline constexpr std::size_t kMaxFileStem = 96;

// `name` as a file-name stem: [A-Za-z0-9._-] kept, every other byte mapped to '_', a leading '.'
// mapped to '_' (so never hidden, never "." or ".."), never empty ("_"), at most kMaxFileStem
// bytes (a longer name keeps its start and gets 8 hex digits of its hash, so two long names
// that differ only at the end still get different files). Distinct names may share a stem
// ("a b" and "a_b"); the stem of a stem is itself.
std::string safeFileStem(std::string_view name);

}  // namespace fxt
