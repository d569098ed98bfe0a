// Writes small glTF files by hand for loader tests: a JSON document plus one binary buffer,
// saved as .gltf (buffer as a base64 data URI) or .glb (buffer as the BIN chunk), and tiny
// uncompressed RGBA PNGs. Written independently of tinygltf so that the loader's reading of
// the format is checked against the spec, not against the same library.
#pragma once

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

namespace fxt::testing {

inline constexpr int kByte = 5120;
inline constexpr int kUnsignedByte = 5121;
inline constexpr int kShort = 5122;
inline constexpr int kUnsignedShort = 5123;
inline constexpr int kUnsignedInt = 5125;
inline constexpr int kFloat = 5126;

inline std::string base64(const std::string& bytes) {
  static const char* alphabet =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const auto b0 = static_cast<unsigned char>(bytes[i]);
    const auto b1 = static_cast<unsigned char>(bytes[i + 1]);
    const auto b2 = static_cast<unsigned char>(bytes[i + 2]);
    out += alphabet[b0 >> 2];
    out += alphabet[((b0 & 3) << 4) | (b1 >> 4)];
    out += alphabet[((b1 & 15) << 2) | (b2 >> 6)];
    out += alphabet[b2 & 63];
  }
  if (i + 1 == bytes.size()) {
    const auto b0 = static_cast<unsigned char>(bytes[i]);
    out += alphabet[b0 >> 2];
    out += alphabet[(b0 & 3) << 4];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const auto b0 = static_cast<unsigned char>(bytes[i]);
    const auto b1 = static_cast<unsigned char>(bytes[i + 1]);
    out += alphabet[b0 >> 2];
    out += alphabet[((b0 & 3) << 4) | (b1 >> 4)];
    out += alphabet[(b1 & 15) << 2];
    out += '=';
  }
  return out;
}

template <typename T>
std::string bytesOf(const std::vector<T>& values) {
  std::string out(values.size() * sizeof(T), '\0');
  if (!values.empty()) std::memcpy(out.data(), values.data(), out.size());
  return out;
}

inline void appendU32(std::string& out, std::uint32_t v) {  // little-endian
  for (int i = 0; i < 4; ++i) out += static_cast<char>((v >> (8 * i)) & 0xffu);
}

inline void writeFile(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// A .glb container (glTF 2.0 spec, section 4.4): 12-byte header, JSON chunk padded with spaces,
// BIN chunk (omitted when empty) padded with zeros.
inline std::string glbBytes(std::string json, std::string bin) {
  while (json.size() % 4 != 0) json += ' ';
  while (bin.size() % 4 != 0) bin += '\0';
  std::string out = "glTF";
  appendU32(out, 2);
  const std::size_t total = 12 + 8 + json.size() + (bin.empty() ? 0 : 8 + bin.size());
  appendU32(out, static_cast<std::uint32_t>(total));
  appendU32(out, static_cast<std::uint32_t>(json.size()));
  appendU32(out, 0x4E4F534Au);  // "JSON"
  out += json;
  if (!bin.empty()) {
    appendU32(out, static_cast<std::uint32_t>(bin.size()));
    appendU32(out, 0x004E4942u);  // "BIN\0"
    out += bin;
  }
  return out;
}

// An 8-bit RGBA PNG with "stored" (uncompressed) deflate blocks: valid for any decoder.
inline std::string pngBytes(int width, int height, const std::vector<std::uint8_t>& rgba) {
  auto crc32 = [](const std::string& data) {
    std::uint32_t crc = 0xffffffffu;
    for (char ch : data) {
      crc ^= static_cast<unsigned char>(ch);
      for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
    }
    return crc ^ 0xffffffffu;
  };
  auto appendBe = [](std::string& out, std::uint32_t v) {
    for (int i = 3; i >= 0; --i) out += static_cast<char>((v >> (8 * i)) & 0xffu);
  };
  auto chunk = [&](std::string& out, const std::string& type, const std::string& data) {
    appendBe(out, static_cast<std::uint32_t>(data.size()));
    out += type + data;
    appendBe(out, crc32(type + data));
  };
  std::string raw;  // each row: filter byte 0 (none), then the pixels
  const auto rowBytes = static_cast<std::size_t>(width) * 4;
  for (int y = 0; y < height; ++y) {
    raw += '\0';
    raw.append(reinterpret_cast<const char*>(rgba.data()) + static_cast<std::size_t>(y) * rowBytes,
               rowBytes);
  }
  std::string zlib = "\x78\x01";
  for (std::size_t pos = 0; pos < raw.size() || pos == 0; pos += 65535) {
    const std::size_t n = std::min<std::size_t>(65535, raw.size() - pos);
    const bool last = pos + n >= raw.size();
    zlib += static_cast<char>(last ? 1 : 0);
    zlib += static_cast<char>(n & 0xff);
    zlib += static_cast<char>(n >> 8);
    zlib += static_cast<char>(~n & 0xff);
    zlib += static_cast<char>((~n >> 8) & 0xff);
    zlib += raw.substr(pos, n);
    if (last) break;
  }
  std::uint32_t a = 1, b = 0;  // Adler-32 of the uncompressed data
  for (char ch : raw) {
    a = (a + static_cast<unsigned char>(ch)) % 65521u;
    b = (b + a) % 65521u;
  }
  appendBe(zlib, (b << 16) | a);
  std::string ihdr;
  appendBe(ihdr, static_cast<std::uint32_t>(width));
  appendBe(ihdr, static_cast<std::uint32_t>(height));
  ihdr += std::string("\x08\x06\x00\x00\x00", 5);  // 8 bits, RGBA, deflate, no filter, no interlace
  std::string out = "\x89PNG\r\n\x1a\n";
  chunk(out, "IHDR", ihdr);
  chunk(out, "IDAT", zlib);
  chunk(out, "IEND", "");
  return out;
}

// A glTF document under construction, with one binary buffer that accessors append to.
class GltfWriter {
 public:
  GltfWriter() { doc["asset"] = {{"version", "2.0"}, {"generator", "fxtruth tests"}}; }

  nlohmann::json doc;
  std::string bin;

  // Appends raw bytes (aligned to 4, as accessors need) as a bufferView; returns its index.
  int addBufferView(const std::string& bytes, int byteStride = 0) {
    while (bin.size() % 4 != 0) bin += '\0';
    nlohmann::json view = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes.size()}};
    if (byteStride != 0) view["byteStride"] = byteStride;
    bin += bytes;
    doc["bufferViews"].push_back(view);
    return static_cast<int>(doc["bufferViews"].size()) - 1;
  }

  int addAccessor(int bufferView, int componentType, const std::string& type, std::size_t count,
                  std::size_t byteOffset = 0, bool normalized = false) {
    nlohmann::json a = {{"bufferView", bufferView},
                        {"componentType", componentType},
                        {"type", type},
                        {"count", count}};
    if (byteOffset != 0) a["byteOffset"] = byteOffset;
    if (normalized) a["normalized"] = true;
    doc["accessors"].push_back(a);
    return static_cast<int>(doc["accessors"].size()) - 1;
  }

  // Tightly packed values in their own bufferView; `components` values per element.
  template <typename T>
  int addData(const std::vector<T>& values, int componentType, const std::string& type,
              int components, bool normalized = false) {
    const int view = addBufferView(bytesOf(values));
    const std::size_t count = values.size() / static_cast<std::size_t>(components);
    return addAccessor(view, componentType, type, count, 0, normalized);
  }

  int addPositions(const std::vector<float>& xyz) { return addData(xyz, kFloat, "VEC3", 3); }
  int addScalars(const std::vector<float>& values) { return addData(values, kFloat, "SCALAR", 1); }

  // A mesh with one primitive; returns the mesh index.
  int addMesh(const std::string& name, nlohmann::json primitive) {
    doc["meshes"].push_back({{"name", name}, {"primitives", nlohmann::json::array({primitive})}});
    return static_cast<int>(doc["meshes"].size()) - 1;
  }

  // One triangle list mesh from positions (and optional indices as UNSIGNED_SHORT).
  int addTriangleMesh(const std::string& name, const std::vector<float>& xyz,
                      const std::vector<std::uint16_t>& indices = {}) {
    nlohmann::json prim = {{"attributes", {{"POSITION", addPositions(xyz)}}}};
    if (!indices.empty()) prim["indices"] = addData(indices, kUnsignedShort, "SCALAR", 1);
    return addMesh(name, prim);
  }

  int addNode(nlohmann::json node) {
    doc["nodes"].push_back(std::move(node));
    return static_cast<int>(doc["nodes"].size()) - 1;
  }

  void setScene(const std::vector<int>& roots) {
    doc["scenes"] = nlohmann::json::array({{{"nodes", roots}}});
    doc["scene"] = 0;
  }

  // .gltf with the buffer embedded as a base64 data URI.
  std::filesystem::path writeGltf(const std::filesystem::path& path) const {
    nlohmann::json d = doc;
    if (!bin.empty()) {
      d["buffers"] = nlohmann::json::array(
          {{{"byteLength", bin.size()},
            {"uri", "data:application/octet-stream;base64," + base64(bin)}}});
    }
    writeFile(path, d.dump(1));
    return path;
  }

  std::string glb() const {
    nlohmann::json d = doc;
    if (!bin.empty()) d["buffers"] = nlohmann::json::array({{{"byteLength", bin.size()}}});
    return glbBytes(d.dump(), bin);
  }

  std::filesystem::path writeGlb(const std::filesystem::path& path) const {
    writeFile(path, glb());
    return path;
  }
};

}  // namespace fxt::testing
