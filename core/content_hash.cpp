#include "core/content_hash.h"

#include <fmt/format.h>

#include <cstring>
#include <fstream>

#include "core/error.h"

namespace fxt {

namespace {
std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}
}  // namespace

void ContentHash::mix(std::uint64_t word) {
  // Two lanes with different rotations and multipliers; each word avalanches through both.
  a_ = splitmix64(a_ ^ word);
  b_ = splitmix64((b_ + 0x632be59bd9b4e019ull) ^ ((word << 29) | (word >> 35)));
}

ContentHash& ContentHash::bytes(const void* data, std::size_t size) {
  const auto* p = static_cast<const unsigned char*>(data);
  std::size_t i = 0;
  for (; i + 8 <= size; i += 8) {
    std::uint64_t w;
    std::memcpy(&w, p + i, 8);
    mix(w);
  }
  std::uint64_t tail = 0;
  // memcpy from a null pointer is undefined even for 0 bytes (an empty vector's data() may be
  // null), so the empty tail is not copied.
  if (size > i) std::memcpy(&tail, p + i, size - i);
  mix(tail ^ (static_cast<std::uint64_t>(size - i) << 56));
  length_ += size;
  return *this;
}

ContentHash& ContentHash::text(std::string_view s) {
  value(s.size());
  return bytes(s.data(), s.size());
}

ContentHash& ContentHash::file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw makeError("{}: cannot read for hashing", path.string());
  std::vector<char> buffer(1 << 20);
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    bytes(buffer.data(), static_cast<std::size_t>(in.gcount()));
  }
  return *this;
}

std::string ContentHash::hex() const {
  return fmt::format("{:016x}{:016x}", splitmix64(a_ ^ length_), splitmix64(b_ + length_));
}

}  // namespace fxt
