#include "core/image_io.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <system_error>
#include <unistd.h>

#include "core/error.h"

namespace fxt {

namespace fs = std::filesystem;

namespace {

// Our metadata keys live under this prefix in the EXR header, apart from OIIO's own attributes.
constexpr const char* kMetaPrefix = "fxtruth.";

fs::path temporarySibling(const fs::path& path) {
  // The pid keeps two processes writing the same entry from sharing a temporary file.
  return path.parent_path() /
         (path.filename().string() + ".tmp" + std::to_string(::getpid()) + path.extension().string());
}

void commitTemporary(const fs::path& tmp, const fs::path& path) {
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw makeError("{}: cannot move the finished file into place: {}", path.string(),
                    ec.message());
  }
}

void writeWithOiio(const fs::path& path, const OIIO::ImageSpec& spec, const void* pixels) {
  if (!path.parent_path().empty()) {
    std::error_code ec;
    fs::create_directories(path.parent_path(), ec);
    if (ec) throw makeError("{}: cannot create folder: {}", path.string(), ec.message());
  }
  const fs::path tmp = temporarySibling(path);
  auto out = OIIO::ImageOutput::create(path.string());
  if (!out) throw makeError("{}: no image writer: {}", path.string(), OIIO::geterror());
  if (!out->open(tmp.string(), spec)) {
    throw makeError("{}: cannot open for writing: {}", path.string(), out->geterror());
  }
  if (!out->write_image(spec.format, pixels) || !out->close()) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw makeError("{}: write failed: {}", path.string(), out->geterror());
  }
  commitTemporary(tmp, path);
}

}  // namespace

void writeExr(const Image& image, const fs::path& path) {
  const auto& names = image.channelNames();
  if (names.empty()) throw makeError("{}: refusing to write an image with no channels", path.string());
  const int nc = static_cast<int>(names.size());
  OIIO::ImageSpec spec(image.width(), image.height(), nc, OIIO::TypeDesc::FLOAT);
  spec.channelnames = names;
  spec.alpha_channel = -1;
  spec.attribute("compression", "zip");
  for (const auto& [key, value] : image.metadata()) spec.attribute(kMetaPrefix + key, value);

  // OIIO wants interleaved pixels; Image is planar.
  std::vector<float> interleaved(image.pixelCount() * names.size());
  for (int c = 0; c < nc; ++c) {
    auto plane = image.channel(names[static_cast<std::size_t>(c)]);
    for (std::size_t i = 0; i < plane.size(); ++i) interleaved[i * names.size() + c] = plane[i];
  }
  writeWithOiio(path, spec, interleaved.data());
}

Image readExr(const fs::path& path) {
  if (!fs::exists(path)) throw makeError("{}: file not found", path.string());
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) throw makeError("{}: cannot read image: {}", path.string(), OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  Image image(spec.width, spec.height);
  const auto nc = static_cast<std::size_t>(spec.nchannels);
  std::vector<float> interleaved(image.pixelCount() * nc);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, interleaved.data())) {
    throw makeError("{}: cannot read pixels (truncated or corrupt?): {}", path.string(),
                    in->geterror());
  }
  for (std::size_t c = 0; c < nc; ++c) {
    auto plane = image.addChannel(spec.channelnames[c]);
    for (std::size_t i = 0; i < plane.size(); ++i) plane[i] = interleaved[i * nc + c];
  }
  const std::string prefix = kMetaPrefix;
  for (const auto& attr : spec.extra_attribs) {
    std::string name = attr.name().string();
    if (name.rfind(prefix, 0) == 0 && attr.type() == OIIO::TypeDesc::STRING) {
      image.metadata()[name.substr(prefix.size())] = attr.get_string();
    }
  }
  in->close();
  return image;
}

float linearToSrgb(float linear) {
  if (linear <= 0.0031308f) return 12.92f * std::max(linear, 0.0f);
  return 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f;
}

float srgbToLinear(float encoded) {
  if (encoded <= 0.04045f) return encoded / 12.92f;
  return std::pow((encoded + 0.055f) / 1.055f, 2.4f);
}

void writePng(const Image& image, const std::vector<std::string>& channels, const fs::path& path,
              const PngToneMap& toneMap) {
  if (channels.size() != 1 && channels.size() != 3) {
    throw makeError("{}: a PNG takes 1 or 3 channels, got {}", path.string(), channels.size());
  }
  std::vector<std::span<const float>> planes;
  for (const auto& name : channels) planes.push_back(image.channel(name));
  std::vector<std::uint8_t> rgb(image.pixelCount() * 3);
  for (std::size_t i = 0; i < image.pixelCount(); ++i) {
    bool bad = false;
    float v[3];
    for (int c = 0; c < 3; ++c) {
      float x = planes[planes.size() == 1 ? 0 : static_cast<std::size_t>(c)][i];
      bad = bad || !std::isfinite(x);
      x *= toneMap.exposure;
      x = toneMap.clampToUnit ? std::clamp(x, 0.0f, 1.0f) : std::max(x, 0.0f) / (1.0f + std::max(x, 0.0f));
      v[c] = x;
    }
    for (int c = 0; c < 3; ++c) {
      const float magenta[3] = {1.0f, 0.0f, 1.0f};
      float s = bad ? magenta[c] : linearToSrgb(v[c]);
      rgb[i * 3 + static_cast<std::size_t>(c)] =
          static_cast<std::uint8_t>(std::lround(std::clamp(s, 0.0f, 1.0f) * 255.0f));
    }
  }
  OIIO::ImageSpec spec(image.width(), image.height(), 3, OIIO::TypeDesc::UINT8);
  spec.attribute("oiio:ColorSpace", "sRGB");
  writeWithOiio(path, spec, rgb.data());
}

}  // namespace fxt
