// The C++ twin of the four motion-blur passes: the shaders' math (motion_blur_math.h) over
// whole images, on float (to check the port) or double (to tell float trouble from the
// algorithm's own error). Multi-threaded over rows; the result does not depend on the threads.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "effects/motionblur/motion_blur_inputs.h"
#include "effects/motionblur/motion_blur_params.h"
#include "effects/texel_grid.h"

namespace fxt {

template <typename T>
struct MotionBlurTwinImages {
  TexelGrid<glm::vec<4, T>> packed;       // encoded velocity xy, depth z, 0 in w
  TexelGrid<glm::vec<2, T>> tileMax;      // px, one texel per tile
  TexelGrid<glm::vec<2, T>> neighborMax;  // px, one texel per tile
  TexelGrid<glm::vec<4, T>> output;       // rgb, a = 1
};

template <typename T>
class MotionBlurTwin {
 public:
  using Vec2 = glm::vec<2, T>;
  using Vec4 = glm::vec<4, T>;

  explicit MotionBlurTwin(const MotionBlurParams& params) : params_(params) {}

  // Each pass as its shader computes it, from the same inputs.
  [[nodiscard]] TexelGrid<Vec4> velocityPass(const TexelGrid<Vec2>& velocity,
                                             const TexelGrid<T>& depth) const;
  [[nodiscard]] TexelGrid<Vec2> tileMaxPass(const TexelGrid<Vec4>& packed) const;
  [[nodiscard]] TexelGrid<Vec2> neighborMaxPass(const TexelGrid<Vec2>& tileMax) const;
  [[nodiscard]] TexelGrid<Vec4> reconstructionPass(const TexelGrid<Vec4>& color,
                                                   const TexelGrid<Vec4>& packed,
                                                   const TexelGrid<Vec2>& neighborMax) const;

  // The four passes in a row, from float inputs converted to T.
  [[nodiscard]] MotionBlurTwinImages<T> run(const MotionBlurInputs& inputs) const;

  [[nodiscard]] const MotionBlurParams& params() const { return params_; }

 private:
  MotionBlurParams params_;
};

extern template class MotionBlurTwin<float>;
extern template class MotionBlurTwin<double>;

// Texel-wise conversion between precisions (float GPU read-backs into the double twin).
template <typename To, typename From>
[[nodiscard]] TexelGrid<To> convertGrid(const TexelGrid<From>& grid) {
  TexelGrid<To> out;
  out.width = grid.width;
  out.height = grid.height;
  out.texels.reserve(grid.texels.size());
  for (const auto& t : grid.texels) out.texels.push_back(To(t));
  return out;
}

}  // namespace fxt
