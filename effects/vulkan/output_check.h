// Nothing a shader failed to write, and no NaN or inf it wrote, is ever scored. Every image a
// pass writes is filled, before the pass runs, with a NaN bit pattern that shader arithmetic does
// not produce (kUnwrittenBits; CommandRecorder::prepareForCompute). After read-back, a texel that
// still holds it in every channel was never written; any other NaN or inf is a non-finite
// output. Either throws fxt::Error naming the shader and pass, the count and the first texel.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

namespace fxt::vk {

class CommandRecorder;
class GpuImage;
struct Readback;

// A quiet NaN with a payload of its own: not the 0x7fc00000 / 0xffc00000 that invalid operations
// give, so a texel holding it was left alone rather than computed.
inline constexpr std::uint32_t kUnwrittenBits = 0x7ff0fadeu;

// Texels [x, x + width) x [y, y + height) of an image.
struct TexelRect {
  int x = 0;
  int y = 0;
  int width = 0;
  int height = 0;
};

// What a pass left in the region of its output it is to write.
struct OutputScan {
  std::size_t texels = 0;     // in the region
  std::size_t unwritten = 0;  // every channel still kUnwrittenBits
  std::size_t nonFinite = 0;  // written, with a NaN or inf in some channel
  int unwrittenX = -1, unwrittenY = -1;  // the first unwritten texel, in reading order
  int nonFiniteX = -1, nonFiniteY = -1;  // the first non-finite texel
  int nonFiniteChannel = -1;
  float nonFiniteValue = 0.0f;

  [[nodiscard]] bool clean() const { return unwritten == 0 && nonFinite == 0; }
};

// Scans `region` of a tightly packed image of `width` x `height` texels, each `channels` floats.
[[nodiscard]] OutputScan scanOutput(std::span<const std::byte> texels, int width, int height,
                                    int channels, const TexelRect& region);

// Throws fxt::Error unless the scan is clean: "<writer> never wrote 40 of 2304 texels of its
// output (first at (3, 0)) ...". `writer` names the shader and the pass.
void requireCleanOutput(const OutputScan& scan, std::string_view writer);

// The read-back `readback` of `image` (after the submission) scanned over `region` (the whole
// image when its width is 0), then requireCleanOutput.
void checkPassOutput(const CommandRecorder& commands, Readback readback, const GpuImage& image,
                     std::string_view writer, const TexelRect& region = {});

// "shader /x/shaders/ao/ao_gather.comp (pass gather)": how an effect names a pass's writer.
[[nodiscard]] std::string passWriter(const std::filesystem::path& shaderRoot,
                                     std::string_view shader, std::string_view pass);

}  // namespace fxt::vk
