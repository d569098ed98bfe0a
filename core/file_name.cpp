#include "core/file_name.h"

#include "core/content_hash.h"

namespace fxt {

namespace {

bool keeps(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' ||
         c == '_' || c == '-';
}

}  // namespace

std::string safeFileStem(std::string_view name) {
  std::string stem;
  stem.reserve(name.size());
  for (char c : name) stem += keeps(c) ? c : '_';
  if (stem.empty()) stem.push_back('_');
  // One leading '_' instead of the dot also rules out "." and "..".
  if (stem.front() == '.') stem.front() = '_';
  if (stem.size() > kMaxFileStem) {
    const std::string tag = ContentHash().text(name).hex().substr(0, 8);
    stem.resize(kMaxFileStem - 1 - tag.size());
    stem.push_back('-');
    stem += tag;
  }
  return stem;
}

}  // namespace fxt
