// Every knob of the motion blur as one plain struct, and the seed's two tiers (current gen,
// DX11) as named instances of it. Settings say what to do; MotionBlurParams (motion_blur_params.h)
// is what they become at one image size. Each knob's one name, unit and range are in its knob
// table (motion_blur_knob_table.h); the defaults of the specialization-constant knobs come from
// shaders/motionblur/motion_blur_shared.h, which the shaders read too.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "shaders/motionblur/motion_blur_shared.h"

namespace fxt {

enum class JitterPattern {
  None,          // every pixel's taps at the same offsets
  Checkerboard,  // current gen: +-1/4 tap spacing alternating per pixel, for the AA pass to smooth
  Random4x4,     // DX11: a fixed 4x4 block of 16 stratified offsets
};

// The quantization of the seed's 0..1 two-channel velocity encode.
enum class VelocityEncoding {
  Float,    // 32-bit float: only float rounding
  Unorm16,  // 16-bit UNORM channels
  Unorm8,   // 8-bit UNORM channels
};

// A length on screen, in pixels or as a fraction of the image height (resolution independence:
// the same setting blurs alike at 720p and 1080p).
enum class ScreenUnit { Pixels, ImageHeight };

struct ScreenLength {
  double value = 0.0;
  ScreenUnit unit = ScreenUnit::Pixels;

  [[nodiscard]] double pixels(int imageHeight) const {
    return unit == ScreenUnit::Pixels ? value : value * imageHeight;
  }
};

struct MotionBlurSettings {
  std::string name = "custom";   // the tier this came from, or "custom"
  int taps = FXT_MB_DEFAULT_TAPS;                  // taps per pixel including the center, odd, [3, 63]
  ScreenLength maxRadius{10.0};  // longest blur (half-exposure displacement); [1, 512] px at the
                                 //   image's size. Velocities are clamped to it and encoded over it
  std::optional<ScreenLength> tileSize;  // TileMax tile side, [1, 512] px; unset: the seed's
                                         //   N = max radius (rounded up to whole pixels)
  JitterPattern jitter = static_cast<JitterPattern>(FXT_MB_DEFAULT_JITTER);
  double softDepthExtent = 0.1;  // depth units (the scene's meters), [1e-9, 1e9]: depth
                                 //   difference over which a tap ramps from front to behind
  double centerWeight = 1.0;     // unitless, (0, 1e6]: the center tap weighs
                                 //   centerWeight / max(|v_C|, 1/2 px); higher: thinner blur
  VelocityEncoding velocityEncoding = static_cast<VelocityEncoding>(FXT_MB_DEFAULT_ENCODING);
  bool branchOnVelocity = FXT_MB_DEFAULT_BRANCH;     // skip the gather where the neighborhood moves <= 1/2 px
  bool alternateVelocities = FXT_MB_DEFAULT_ALTERNATE;  // every other tap along v_C instead of v_N
};

// The seed's table, exactly: 7 taps (6 + center), checkerboard jitter, max blur 10 px, branch on
// velocity, packed depth, alternating v_C / v_N. Knobs the table leaves open keep the defaults.
inline const MotionBlurSettings kMotionBlurCurrentGen = [] {
  MotionBlurSettings s;
  s.name = "current-gen";
  s.taps = 7;
  s.maxRadius = {10.0, ScreenUnit::Pixels};
  s.jitter = JitterPattern::Checkerboard;
  return s;
}();

// The seed's DX11 column: 9 taps, 4x4 randomized jitter, max blur 18 px; the rest as current gen.
inline const MotionBlurSettings kMotionBlurDx11 = [] {
  MotionBlurSettings s;
  s.name = "dx11";
  s.taps = 9;
  s.maxRadius = {18.0, ScreenUnit::Pixels};
  s.jitter = JitterPattern::Random4x4;
  return s;
}();

// "current-gen" or "dx11"; throws fxt::Error listing the tiers for any other name.
[[nodiscard]] const MotionBlurSettings& motionBlurTier(std::string_view name);
[[nodiscard]] std::vector<std::string> motionBlurTierNames();

// Throws fxt::Error naming the field and its value when a knob is out of range (the checks
// that need the image size are in resolveMotionBlur).
void validate(const MotionBlurSettings& settings);

// "taps 7, max radius 10 px, tile = max radius, jitter checkerboard, ...": logs and metadata.
[[nodiscard]] std::string describe(const MotionBlurSettings& settings);

[[nodiscard]] const char* jitterName(JitterPattern jitter);
[[nodiscard]] const char* encodingName(VelocityEncoding encoding);
[[nodiscard]] const char* unitName(ScreenUnit unit);
// Inverse of the names above; throw fxt::Error listing the valid names.
[[nodiscard]] JitterPattern parseJitter(std::string_view name);
[[nodiscard]] VelocityEncoding parseEncoding(std::string_view name);
[[nodiscard]] ScreenUnit parseUnit(std::string_view name);

}  // namespace fxt
