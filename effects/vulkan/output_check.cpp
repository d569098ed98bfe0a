#include "effects/vulkan/output_check.h"

#include <fmt/format.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <string>

#include "core/error.h"
#include "effects/vulkan/command_recorder.h"
#include "effects/vulkan/gpu_image.h"

namespace fxt::vk {

OutputScan scanOutput(std::span<const std::byte> texels, int width, int height, int channels,
                      const TexelRect& region) {
  FXT_CHECK(width > 0 && height > 0 && channels > 0);
  FXT_CHECK_EQ(texels.size(), static_cast<std::size_t>(width) * static_cast<std::size_t>(height) *
                                  static_cast<std::size_t>(channels) * sizeof(float));
  FXT_CHECK_MSG(region.x >= 0 && region.y >= 0 && region.width >= 0 && region.height >= 0 &&
                    region.x + region.width <= width && region.y + region.height <= height,
                "region ({}, {}) {}x{} outside a {}x{} image", region.x, region.y, region.width,
                region.height, width, height);
  OutputScan scan;
  scan.texels = static_cast<std::size_t>(region.width) * static_cast<std::size_t>(region.height);
  const auto words = static_cast<std::size_t>(channels);
  std::uint32_t texel[4];
  FXT_CHECK_LE(words, std::size(texel));
  const auto rowWords = static_cast<std::size_t>(width) * words;
  const auto* base = texels.data();
  // A row whose every word has a finite exponent holds neither the pattern (a NaN) nor a NaN or
  // inf: one pass over its words, which is all a clean output costs.
  const auto rowIsFinite = [&](int y) {
    std::uint32_t allOnes = 0;
    const std::byte* row = base + (static_cast<std::size_t>(y) * rowWords +
                                   static_cast<std::size_t>(region.x) * words) * sizeof(float);
    const std::size_t n = static_cast<std::size_t>(region.width) * words;
    for (std::size_t i = 0; i < n; ++i) {
      std::uint32_t w;
      std::memcpy(&w, row + i * sizeof(float), sizeof(w));
      allOnes |= static_cast<std::uint32_t>((w & 0x7f800000u) == 0x7f800000u);
    }
    return allOnes == 0;
  };
  for (int y = region.y; y < region.y + region.height; ++y) {
    if (rowIsFinite(y)) continue;
    for (int x = region.x; x < region.x + region.width; ++x) {
      const std::size_t offset =
          (static_cast<std::size_t>(y) * rowWords + static_cast<std::size_t>(x) * words) *
          sizeof(float);
      std::memcpy(texel, base + offset, words * sizeof(float));
      bool untouched = true;
      int bad = -1;
      for (std::size_t c = 0; c < words; ++c) {
        untouched = untouched && texel[c] == kUnwrittenBits;
        if (bad < 0 && !std::isfinite(std::bit_cast<float>(texel[c]))) bad = static_cast<int>(c);
      }
      if (untouched) {
        if (scan.unwritten++ == 0) scan.unwrittenX = x, scan.unwrittenY = y;
      } else if (bad >= 0) {
        if (scan.nonFinite++ == 0) {
          scan.nonFiniteX = x, scan.nonFiniteY = y;
          scan.nonFiniteChannel = bad;
          scan.nonFiniteValue = std::bit_cast<float>(texel[bad]);
        }
      }
    }
  }
  return scan;
}

void requireCleanOutput(const OutputScan& scan, std::string_view writer) {
  if (scan.clean()) return;
  std::string message;
  if (scan.unwritten > 0) {
    message = fmt::format(
        "{} never wrote {} of {} texels of its output (first at ({}, {})): they would be scored "
        "from uninitialized memory",
        writer, scan.unwritten, scan.texels, scan.unwrittenX, scan.unwrittenY);
  }
  if (scan.nonFinite > 0) {
    message += fmt::format(
        "{}{} wrote NaN or inf to {} of {} texels of its output (first: {} in channel {} at ({}, "
        "{})): a non-finite output is never scored",
        message.empty() ? "" : "; ", message.empty() ? std::string(writer) : std::string("it"),
        scan.nonFinite, scan.texels, scan.nonFiniteValue, scan.nonFiniteChannel, scan.nonFiniteX,
        scan.nonFiniteY);
  }
  throw Error(message);
}

void checkPassOutput(const CommandRecorder& commands, Readback readback, const GpuImage& image,
                     std::string_view writer, const TexelRect& region) {
  const TexelRect whole{0, 0, image.width(), image.height()};
  const auto channels = static_cast<int>(texelBytes(image.format()) / sizeof(float));
  requireCleanOutput(scanOutput(commands.read(readback), image.width(), image.height(), channels,
                                region.width == 0 ? whole : region),
                     writer);
}

std::string passWriter(const std::filesystem::path& shaderRoot, std::string_view shader,
                       std::string_view pass) {
  return fmt::format("shader {} (pass {})", (shaderRoot / shader).string(), pass);
}

}  // namespace fxt::vk
