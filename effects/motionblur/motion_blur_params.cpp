#include "effects/motionblur/motion_blur_params.h"

#include <cmath>

#include "core/error.h"

namespace fxt {

namespace {

constexpr double kMaxPixels = 512.0;  // keeps the TileMax loop (tile^2 reads) bounded

double resolvedPixels(std::string_view field, const ScreenLength& length, int width, int height) {
  const double px = length.pixels(height);
  if (!(px >= 1.0 && px <= kMaxPixels)) {
    throw makeError("motion blur: {}: {:g} {} is {:g} px at {}x{}; it must be 1..{:g} px", field,
                    length.value, unitName(length.unit), px, width, height, kMaxPixels);
  }
  return px;
}

}  // namespace

MotionBlurVariant variantOf(const MotionBlurSettings& s) {
  return {s.taps, s.jitter, s.velocityEncoding, s.branchOnVelocity, s.alternateVelocities};
}

MotionBlurParams resolveMotionBlur(const MotionBlurSettings& s, int width, int height) {
  validate(s);
  if (width < 1 || height < 1 || width > 65536 || height > 65536) {
    throw makeError("motion blur: image size {}x{} out of range (1..65536 per side)", width,
                    height);
  }
  const double radius = resolvedPixels("max_radius", s.maxRadius, width, height);
  // The seed's N = max radius, in whole pixels; rounding up keeps every velocity within one tile.
  const double tile =
      s.tileSize ? resolvedPixels("tile_size", *s.tileSize, width, height) : std::ceil(radius);
  MotionBlurParams p;
  auto& c = p.constants;
  c.width = width;
  c.height = height;
  c.tileSize = static_cast<int>(std::lround(tile));
  c.tilesX = (width + c.tileSize - 1) / c.tileSize;
  c.tilesY = (height + c.tileSize - 1) / c.tileSize;
  c.maxRadius = static_cast<float>(radius);
  c.softDepthExtent = static_cast<float>(s.softDepthExtent);
  c.centerWeight = static_cast<float>(s.centerWeight);
  p.variant = variantOf(s);
  return p;
}

}  // namespace fxt
