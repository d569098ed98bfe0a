#include "core/image_io.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <span>
#include <system_error>

#include "core/atomic_file.h"
#include "core/error.h"

namespace fxt {

namespace fs = std::filesystem;

namespace {

// Our metadata keys live under this prefix in the EXR header, apart from OIIO's own attributes.
constexpr const char* kMetaPrefix = "fxtruth.";

// Rows per strip when converting between Image's planes and OIIO's interleaved scanlines:
// a strip costs width * 64 * channels floats instead of a second copy of the whole image.
constexpr int kStripRows = 64;

// The writer's file, written with checked system calls. OpenImageIO's own file proxy writes
// through stdio and misses a failed final flush: on a full disk a small EXR came out truncated
// and was reported written. Sequential writes are buffered here; the first failure is kept.
class CheckedFileProxy final : public OIIO::Filesystem::IOProxy {
 public:
  explicit CheckedFileProxy(const fs::path& path) : IOProxy(path.string(), Write) {
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd_ < 0) {
      failure_ = errno;
      m_mode = Closed;
    }
  }
  ~CheckedFileProxy() override {
    if (fd_ >= 0) ::close(fd_);
  }
  CheckedFileProxy(const CheckedFileProxy&) = delete;
  CheckedFileProxy& operator=(const CheckedFileProxy&) = delete;

  const char* proxytype() const override { return "fxtruth-checked-file"; }
  size_t write(const void* data, size_t size) override {
    if (m_pos != bufferStart_ + static_cast<int64_t>(buffer_.size())) flushBuffer();
    if (buffer_.empty()) bufferStart_ = m_pos;
    const auto* bytes = static_cast<const char*>(data);
    buffer_.insert(buffer_.end(), bytes, bytes + size);
    m_pos += static_cast<int64_t>(size);
    if (buffer_.size() >= kBufferBytes) flushBuffer();
    return failure_ ? 0 : size;
  }
  size_t pwrite(const void* data, size_t size, int64_t offset) override {
    flushBuffer();
    return writeAt(data, size, offset);
  }
  size_t size() const override {
    return static_cast<size_t>(std::max(extent_, bufferStart_ + static_cast<int64_t>(buffer_.size())));
  }
  void flush() const override { flushBuffer(); }
  void close() override {
    flushBuffer();
    if (fd_ >= 0 && ::close(fd_) != 0 && !failure_) failure_ = errno;
    fd_ = -1;
    m_mode = Closed;
  }
  // The errno of the first failed call, 0 when all succeeded.
  [[nodiscard]] int failure() const { return failure_; }

 private:
  static constexpr std::size_t kBufferBytes = 1 << 20;

  size_t writeAt(const void* data, size_t size, int64_t offset) const {
    size_t done = 0;
    while (done < size && !failure_) {
      const ssize_t n = ::pwrite(fd_, static_cast<const char*>(data) + done, size - done,
                                 static_cast<off_t>(offset + static_cast<int64_t>(done)));
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) {
        failure_ = errno;
        break;
      }
      done += static_cast<size_t>(n);
    }
    extent_ = std::max(extent_, offset + static_cast<int64_t>(done));
    return done;
  }
  void flushBuffer() const {
    if (buffer_.empty()) return;
    (void)writeAt(buffer_.data(), buffer_.size(), bufferStart_);
    buffer_.clear();
  }

  int fd_ = -1;
  mutable int failure_ = 0;
  mutable std::vector<char> buffer_;  // bytes at [bufferStart_, bufferStart_ + size)
  mutable int64_t bufferStart_ = 0;
  mutable int64_t extent_ = 0;
};

// `fill(y0, y1, strip)` interleaves rows [y0, y1) into `strip`. The file appears whole or not
// at all (AtomicFileWrite); any failure names the file and leaves nothing behind.
template <typename Fill>
void writeWithOiio(const fs::path& path, const OIIO::ImageSpec& spec, std::size_t bytesPerValue, Fill&& fill) {
  AtomicFileWrite file(path);
  CheckedFileProxy proxy(file.tempPath());
  if (proxy.failure()) {
    throw makeError("{}: cannot create a temporary file in its folder: {}", path.string(),
                    std::system_category().message(proxy.failure()));
  }
  // The writer is chosen by the target's extension; it writes through the proxy.
  auto out = OIIO::ImageOutput::create(path.string());
  if (!out) throw makeError("{}: no image writer: {}", path.string(), OIIO::geterror());
  FXT_CHECK_MSG(out->supports("ioproxy"), "the {} writer takes no IOProxy", out->format_name());
  if (!out->set_ioproxy(&proxy) || !out->open(file.tempPath().string(), spec)) {
    throw makeError("{}: cannot open for writing: {}", path.string(), out->geterror());
  }
  // The system's reason when a call failed, else the writer's own words.
  auto failed = [&](std::string why) {
    if (proxy.failure()) why = std::system_category().message(proxy.failure()) + (why.empty() ? "" : " (" + why + ")");
    return makeError("{}: write failed: {}", path.string(), why);
  };
  const std::size_t rowValues = static_cast<std::size_t>(spec.width) * static_cast<std::size_t>(spec.nchannels);
  std::vector<unsigned char> strip(rowValues * static_cast<std::size_t>(std::min(kStripRows, spec.height)) * bytesPerValue);
  for (int y0 = 0; y0 < spec.height; y0 += kStripRows) {
    const int y1 = std::min(spec.height, y0 + kStripRows);
    fill(y0, y1, strip.data());
    if (!out->write_scanlines(y0, y1, 0, spec.format, strip.data())) {
      const std::string why = out->geterror();
      (void)out->close();
      throw failed(why);
    }
  }
  const bool closed = out->close();
  proxy.close();
  if (!closed || proxy.failure()) throw failed(closed ? "" : out->geterror());
  file.commit();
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
  std::vector<std::span<const float>> planes;
  for (const auto& name : names) planes.push_back(image.channel(name));
  const std::size_t width = static_cast<std::size_t>(image.width());
  writeWithOiio(path, spec, sizeof(float), [&](int y0, int y1, void* strip) {
    auto* out = static_cast<float*>(strip);
    const std::size_t first = static_cast<std::size_t>(y0) * width;
    const std::size_t count = static_cast<std::size_t>(y1 - y0) * width;
    for (std::size_t c = 0; c < planes.size(); ++c) {
      for (std::size_t i = 0; i < count; ++i) out[i * planes.size() + c] = planes[c][first + i];
    }
  });
}

Image readExr(const fs::path& path) {
  if (!fs::exists(path)) throw makeError("{}: file not found", path.string());
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) throw makeError("{}: cannot read image: {}", path.string(), OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  Image image(spec.width, spec.height);
  const auto nc = static_cast<std::size_t>(spec.nchannels);
  std::vector<std::span<float>> planes;
  for (std::size_t c = 0; c < nc; ++c) planes.push_back(image.addChannel(spec.channelnames[c]));
  const std::size_t width = static_cast<std::size_t>(spec.width);
  std::vector<float> strip(width * nc * static_cast<std::size_t>(std::min(kStripRows, spec.height)));
  for (int y0 = 0; y0 < spec.height; y0 += kStripRows) {
    const int y1 = std::min(spec.height, y0 + kStripRows);
    if (!in->read_scanlines(0, 0, spec.y + y0, spec.y + y1, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT,
                            strip.data())) {
      throw makeError("{}: cannot read pixels (truncated or corrupt?): {}", path.string(), in->geterror());
    }
    const std::size_t first = static_cast<std::size_t>(y0) * width;
    const std::size_t count = static_cast<std::size_t>(y1 - y0) * width;
    for (std::size_t c = 0; c < nc; ++c) {
      for (std::size_t i = 0; i < count; ++i) planes[c][first + i] = strip[i * nc + c];
    }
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

namespace {

std::uint8_t srgb8Direct(float linear) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(linearToSrgb(linear), 0.0f, 1.0f) * 255.0f));
}

// The codes' thresholds (threshold[k]: the smallest float in [0, 1] whose code is at least k,
// by bisection over the floats' bit patterns, which order non-negative floats as integers),
// and the code at the start of each of kBuckets equal steps of [0, 1]. The steepest part of
// the curve (the linear toe, 12.92 * 255 codes per unit) puts at most 0.4 thresholds in a
// step, so a value's code is its step's or the next: one comparison decides.
constexpr int kBuckets = 8192;
struct Srgb8Table {
  std::array<float, 257> threshold{};  // [256]: past 1, so code 255 never moves on
  std::array<std::uint8_t, kBuckets + 1> start{};
};

const Srgb8Table& srgb8Table() {
  static const Srgb8Table table = [] {
    Srgb8Table t;
    for (int k = 1; k < 256; ++k) {
      std::uint32_t lo = std::bit_cast<std::uint32_t>(0.0f), hi = std::bit_cast<std::uint32_t>(1.0f);
      while (hi - lo > 1) {  // code(lo) < k <= code(hi)
        const std::uint32_t mid = lo + (hi - lo) / 2;
        (srgb8Direct(std::bit_cast<float>(mid)) >= k ? hi : lo) = mid;
      }
      t.threshold[static_cast<std::size_t>(k)] = std::bit_cast<float>(hi);
    }
    t.threshold[256] = 2.0f;
    for (int b = 0; b <= kBuckets; ++b) {
      const std::uint8_t code = srgb8Direct(static_cast<float>(b) / kBuckets);
      t.start[static_cast<std::size_t>(b)] = code;
      // At most one threshold inside the step: the one after next lies past its end.
      FXT_CHECK(code >= 254 || t.threshold[static_cast<std::size_t>(code) + 2] >= static_cast<float>(b + 1) / kBuckets);
    }
    return t;
  }();
  return table;
}

}  // namespace

std::uint8_t srgb8(float linear01) {
  const Srgb8Table& t = srgb8Table();
  const float x = linear01 > 0.0f ? std::min(linear01, 1.0f) : 0.0f;  // NaN reads 0
  const std::uint8_t code = t.start[static_cast<std::size_t>(x * kBuckets)];  // exact: a power of 2
  return static_cast<std::uint8_t>(code + (x >= t.threshold[static_cast<std::size_t>(code) + 1] ? 1 : 0));
}

void writePng(const Image& image, const std::vector<std::string>& channels, const fs::path& path,
              const PngToneMap& toneMap) {
  if (channels.size() != 1 && channels.size() != 3) {
    throw makeError("{}: a PNG takes 1 or 3 channels, got {}", path.string(), channels.size());
  }
  std::vector<std::span<const float>> planes;
  for (const auto& name : channels) planes.push_back(image.channel(name));
  auto encode = [&](std::size_t i, std::uint8_t* rgb) {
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
      const std::uint8_t magenta[3] = {255, 0, 255};
      rgb[c] = bad ? magenta[c] : srgb8(v[c]);
    }
  };
  OIIO::ImageSpec spec(image.width(), image.height(), 3, OIIO::TypeDesc::UINT8);
  spec.attribute("oiio:ColorSpace", "sRGB");
  // Previews: zlib's fastest level writes them in about half the time of its default (6), for
  // files some 20% larger; a run writes several per row.
  spec.attribute("png:compressionLevel", 1);
  const std::size_t width = static_cast<std::size_t>(image.width());
  writeWithOiio(path, spec, 1, [&](int y0, int y1, void* strip) {
    auto* out = static_cast<std::uint8_t*>(strip);
    const std::size_t first = static_cast<std::size_t>(y0) * width;
    const std::size_t count = static_cast<std::size_t>(y1 - y0) * width;
    for (std::size_t i = 0; i < count; ++i) encode(first + i, out + i * 3);
  });
}

}  // namespace fxt
