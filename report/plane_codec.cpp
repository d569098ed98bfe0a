#include "report/plane_codec.h"

#include <Imath/half.h>
#include <OpenImageIO/strutil.h>
#include <zlib.h>

#include <cstring>

#include "core/error.h"

namespace fxt::report {

namespace {

constexpr const char* kEncoding = "f16-deflate-b64";

std::string base64Decode(const std::string& text) {
  static const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  unsigned int buffer = 0;
  int bits = 0;
  for (const char c : text) {
    if (c == '=') break;
    const auto v = alphabet.find(c);
    if (v == std::string::npos) throw makeError("report plane: bad base64 character");
    buffer = (buffer << 6) | static_cast<unsigned int>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>((buffer >> bits) & 0xFFu);
    }
  }
  return out;
}

}  // namespace

float roundToHalf(float value) { return static_cast<float>(Imath::half(value)); }

nlohmann::json encodePlane(std::span<const float> values, int width, int height) {
  FXT_CHECK(values.size() == static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  std::vector<std::uint16_t> halves(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) halves[i] = Imath::half(values[i]).bits();
  const auto* raw = reinterpret_cast<const Bytef*>(halves.data());
  const uLong rawSize = static_cast<uLong>(halves.size() * sizeof(std::uint16_t));
  uLongf packedSize = compressBound(rawSize);
  std::string packed(packedSize, '\0');
  // Level 1: the report is written at the end of every run; on the default run level 6 makes
  // it 4% smaller (9.1 against 9.5 MB) for 15% more of its CPU time.
  if (compress2(reinterpret_cast<Bytef*>(packed.data()), &packedSize, raw, rawSize, 1) != Z_OK) {
    throw makeError("report: zlib failed to compress a {}x{} plane", width, height);
  }
  packed.resize(packedSize);
  return {{"w", width}, {"h", height}, {"enc", kEncoding}, {"data", OIIO::Strutil::base64_encode(packed)}};
}

std::vector<float> decodePlane(const nlohmann::json& plane) {
  if (plane.at("enc") != kEncoding) throw makeError("report plane: unknown encoding {}", plane.at("enc").dump());
  const auto count = plane.at("w").get<std::size_t>() * plane.at("h").get<std::size_t>();
  const std::string packed = base64Decode(plane.at("data").get<std::string>());
  std::vector<std::uint16_t> halves(count);
  uLongf rawSize = static_cast<uLongf>(count * sizeof(std::uint16_t));
  if (uncompress(reinterpret_cast<Bytef*>(halves.data()), &rawSize, reinterpret_cast<const Bytef*>(packed.data()),
                 static_cast<uLong>(packed.size())) != Z_OK ||
      rawSize != count * sizeof(std::uint16_t)) {
    throw makeError("report plane: the data does not inflate to {} values", count);
  }
  std::vector<float> out(count);
  for (std::size_t i = 0; i < count; ++i) {
    Imath::half h;
    h.setBits(halves[i]);
    out[i] = static_cast<float>(h);
  }
  return out;
}

}  // namespace fxt::report
