// What the motion blur reads, taken from an image by the G-buffer's channel names (the EXR
// convention of DESIGN.md: effects never include groundtruth/, they meet through images), and a
// count of the input values that the non-finite policy will replace.
#pragma once

#include <cstddef>
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>
#include <string>

#include "core/image.h"
#include "effects/texel_grid.h"

namespace fxt {

namespace mbchannels {
inline constexpr const char* kColor[3] = {"color.R", "color.G", "color.B"};  // linear RGB
inline constexpr const char* kDepth = "gbuffer.Z";  // linear depth -z_camera, +inf on sky
// Half of the screen displacement over the exposure, px, x right and y down.
inline constexpr const char* kVelocity[2] = {"velocity.X", "velocity.Y"};
}  // namespace mbchannels

struct MotionBlurInputs {
  TexelGrid<glm::vec4> color;     // rgb, a = 1
  TexelGrid<glm::vec2> velocity;  // px
  TexelGrid<float> depth;         // linear

  [[nodiscard]] int width() const { return color.width; }
  [[nodiscard]] int height() const { return color.height; }
};

// Throws fxt::Error naming a missing channel and the channels the image has.
[[nodiscard]] MotionBlurInputs motionBlurInputs(const Image& gbuffer);

// Input values the shaders will replace (docs/effects-motion-blur.md, "Non-finite input"):
// reported, so that nothing is replaced silently. +inf depth is sky, not a fault.
struct InputHealth {
  std::size_t nonFiniteColor = 0;     // color channels that are NaN or +-inf (read as 0)
  std::size_t nonFiniteVelocity = 0;  // velocity components NaN (read as 0) or +-inf (clamped)
  std::size_t badDepth = 0;           // depths NaN (read as far), -inf or negative (read as 0)

  [[nodiscard]] bool clean() const { return nonFiniteColor + nonFiniteVelocity + badDepth == 0; }
  // "3 non-finite color values, 1 non-finite velocity component": empty when clean.
  [[nodiscard]] std::string describe() const;
};

[[nodiscard]] InputHealth inspect(const MotionBlurInputs& inputs);

}  // namespace fxt
