// The motion-blur settings resolved for one image size: exactly what the shaders receive (push
// constants and specialization constants) and what the C++ twin computes with, so that the two
// are given the same numbers.
#pragma once

#include "effects/motionblur/motion_blur_settings.h"
#include "shaders/motionblur/motion_blur_shared.h"

namespace fxt {

// The knobs that select a shader variant (specialization constants): fixed per pipeline.
struct MotionBlurVariant {
  int taps = 7;
  JitterPattern jitter = JitterPattern::Checkerboard;
  VelocityEncoding encoding = VelocityEncoding::Float;
  bool branchOnVelocity = true;
  bool alternateVelocities = true;

  bool operator==(const MotionBlurVariant&) const = default;
};

struct MotionBlurParams {
  shader::MotionBlurConstants constants{};  // per image size: the push constants
  MotionBlurVariant variant;
};

static_assert(sizeof(shader::MotionBlurConstants) == 32, "push constants: 8 x 32-bit, no padding");
static_assert(static_cast<int>(JitterPattern::None) == FXT_MB_JITTER_NONE &&
              static_cast<int>(JitterPattern::Checkerboard) == FXT_MB_JITTER_CHECKERBOARD &&
              static_cast<int>(JitterPattern::Random4x4) == FXT_MB_JITTER_RANDOM_4X4);
static_assert(static_cast<int>(VelocityEncoding::Float) == FXT_MB_ENCODING_FLOAT &&
              static_cast<int>(VelocityEncoding::Unorm16) == FXT_MB_ENCODING_UNORM16 &&
              static_cast<int>(VelocityEncoding::Unorm8) == FXT_MB_ENCODING_UNORM8);

[[nodiscard]] MotionBlurVariant variantOf(const MotionBlurSettings& settings);

// Validates `settings`, converts its lengths to pixels at width x height, and sizes the tile
// grid. Throws fxt::Error naming the field when a length falls outside 1..512 px at this size.
[[nodiscard]] MotionBlurParams resolveMotionBlur(const MotionBlurSettings& settings, int width,
                                                 int height);

}  // namespace fxt
