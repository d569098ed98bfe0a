#include "core/file_name.h"

#include <cctype>

namespace fxt {

std::string safeFileStem(std::string_view name) {
  std::string out;
  for (char c : name) {
    const bool keep = std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.';
    out += keep ? c : '_';
    if (out.size() == 96) break;
  }
  if (out.empty()) return "unnamed";
  if (out.front() == '.') out.front() = '_';  // no hidden files, no "." or ".."
  return out;
}

}  // namespace fxt
