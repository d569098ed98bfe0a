// Image files: EXR with named float channels and header metadata (any EXR viewer shows them),
// and tone-mapped sRGB PNG for reports. Through OpenImageIO.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/image.h"

namespace fxt {

// Writes every channel of `image` as 32-bit float, and its metadata as string attributes.
// Atomic (core/atomic_file.h): a uniquely named temporary beside `path`, fsynced and renamed,
// so a crash or a full disk never leaves half a file, and concurrent writers never collide.
// Throws fxt::Error naming the file (and OpenImageIO's reason) on any failure.
void writeExr(const Image& image, const std::filesystem::path& path);

// Reads all channels and the string attributes. Throws fxt::Error naming the file on failure
// (missing, truncated, not an image).
Image readExr(const std::filesystem::path& path);

struct PngToneMap {
  float exposure = 1.0f;  // linear scale before the curve, (0, inf)
  bool clampToUnit = true;  // true: clamp to [0, 1]; false: Reinhard x / (1 + x)
};

// Writes three channels (or one, repeated) as 8-bit sRGB PNG, atomically like writeExr.
// Non-finite values become magenta so they cannot hide.
void writePng(const Image& image, const std::vector<std::string>& channels,
              const std::filesystem::path& path, const PngToneMap& toneMap = {});

float linearToSrgb(float linear);
float srgbToLinear(float encoded);
// The 8-bit sRGB code of a linear value, clamped to [0, 1] (NaN reads 0): exactly
// lround(linearToSrgb(x) * 255) there. Looked up among the smallest linear value of each code
// (computed once) instead of computed by powf, which was a third of a PNG preview's time.
std::uint8_t srgb8(float linear01);

}  // namespace fxt
