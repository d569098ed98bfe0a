#include "effects/motionblur/motion_blur_inputs.h"

#include <fmt/format.h>

#include <cmath>
#include <vector>

namespace fxt {

MotionBlurInputs motionBlurInputs(const Image& g) {
  // channel() throws naming the missing channel and the ones the image has.
  const auto r = g.channel(mbchannels::kColor[0]);
  const auto gr = g.channel(mbchannels::kColor[1]);
  const auto b = g.channel(mbchannels::kColor[2]);
  const auto z = g.channel(mbchannels::kDepth);
  const auto vx = g.channel(mbchannels::kVelocity[0]);
  const auto vy = g.channel(mbchannels::kVelocity[1]);
  MotionBlurInputs in{TexelGrid<glm::vec4>(g.width(), g.height()),
                      TexelGrid<glm::vec2>(g.width(), g.height()),
                      TexelGrid<float>(g.width(), g.height())};
  for (std::size_t i = 0; i < g.pixelCount(); ++i) {
    in.color.texels[i] = {r[i], gr[i], b[i], 1.0f};
    in.velocity.texels[i] = {vx[i], vy[i]};
    in.depth.texels[i] = z[i];
  }
  return in;
}

std::string InputHealth::describe() const {
  std::vector<std::string> parts;
  if (nonFiniteColor)
    parts.push_back(fmt::format("{} non-finite color values (read as 0)", nonFiniteColor));
  if (nonFiniteVelocity) {
    parts.push_back(
        fmt::format("{} non-finite velocity components (NaN read as 0, inf clamped to "
                    "the max radius)",
                    nonFiniteVelocity));
  }
  if (badDepth)
    parts.push_back(
        fmt::format("{} NaN or negative depths (NaN read as far, negative as 0)", badDepth));
  return fmt::format("{}", fmt::join(parts, ", "));
}

InputHealth inspect(const MotionBlurInputs& in) {
  InputHealth h;
  for (const auto& c : in.color.texels) {
    for (int k = 0; k < 3; ++k) h.nonFiniteColor += !std::isfinite(c[k]);
  }
  for (const auto& v : in.velocity.texels) {
    h.nonFiniteVelocity += !std::isfinite(v.x);
    h.nonFiniteVelocity += !std::isfinite(v.y);
  }
  for (float z : in.depth.texels) h.badDepth += std::isnan(z) || z < 0.0f;
  return h;
}

}  // namespace fxt
