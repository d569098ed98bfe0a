// A streaming 128-bit content hash (two decorrelated 64-bit lanes) for cache keys: fed with
// the exact bits of everything that affects a result, printed as 32 hex digits.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace fxt {

class ContentHash {
 public:
  ContentHash& bytes(const void* data, std::size_t size);
  ContentHash& text(std::string_view s);  // length-prefixed, so "ab"+"c" != "a"+"bc"
  template <typename T>
    requires std::is_trivially_copyable_v<T>
  ContentHash& value(const T& v) {
    return bytes(&v, sizeof(T));
  }
  template <typename T>
    requires std::is_trivially_copyable_v<T>
  ContentHash& values(std::span<const T> v) {
    value(v.size());
    return bytes(v.data(), v.size_bytes());
  }
  template <typename T>
  ContentHash& values(const std::vector<T>& v) {
    return values(std::span<const T>(v));
  }
  // The file's bytes (throws fxt::Error naming the file when it cannot be read).
  ContentHash& file(const std::filesystem::path& path);

  [[nodiscard]] std::string hex() const;

 private:
  void mix(std::uint64_t word);

  std::uint64_t a_ = 0x243f6a8885a308d3ull;  // digits of pi: nothing up the sleeve
  std::uint64_t b_ = 0x13198a2e03707344ull;
  std::uint64_t length_ = 0;
};

}  // namespace fxt
