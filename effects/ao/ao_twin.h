// The C++ twin of the AO passes: the shaders' math (ao_math.h) over whole images, on float (to
// check the port) or double (to tell float trouble from the algorithm's own error). Each pass
// takes what the previous one wrote, so a parity test can feed it the GPU's images and see that
// pass's own difference. Multi-threaded over rows; the result does not depend on the threads.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "effects/ao/ao_inputs.h"
#include "effects/ao/ao_params.h"
#include "effects/texel_grid.h"

namespace fxt {

template <typename T>
struct AoTwinImages {
  TexelGrid<T> atlas;                  // camera-space z, every level (texels no level covers: 0)
  TexelGrid<glm::vec<4, T>> normals;   // unit camera-space, w 0
  TexelGrid<glm::vec<2, T>> gathered;  // (V, z)
  TexelGrid<glm::vec<2, T>> blurredX;  // empty without blur
  TexelGrid<glm::vec<2, T>> blurred;   // empty without blur
  TexelGrid<T> visibility;             // the effect's output: blurred (or gathered) V
};

template <typename T>
class AoEffectTwin {
 public:
  using Vec2 = glm::vec<2, T>;
  using Vec4 = glm::vec<4, T>;

  explicit AoEffectTwin(const AoEffectParams& params) : params_(params) {}

  // Each pass as its shader computes it. `storedDepth` and `storedNormals` are what the input
  // images hold (AoStoredInputs); the normal pass reads `storedNormals` for G-buffer normals
  // and the atlas's level 0 for normals from depth.
  [[nodiscard]] TexelGrid<T> cameraSpaceZPass(const TexelGrid<T>& storedDepth) const;
  [[nodiscard]] TexelGrid<Vec4> normalPass(const TexelGrid<Vec4>& storedNormals,
                                           const TexelGrid<T>& atlas) const;
  [[nodiscard]] TexelGrid<T> depthMipPass(TexelGrid<T> atlas) const;
  [[nodiscard]] TexelGrid<Vec2> gatherPass(const TexelGrid<T>& atlas,
                                           const TexelGrid<Vec4>& normals) const;
  [[nodiscard]] TexelGrid<Vec2> blurPass(const TexelGrid<Vec2>& source, BlurAxis axis) const;

  // Every pass in a row, from the stored inputs converted to T.
  [[nodiscard]] AoTwinImages<T> run(const AoStoredInputs& stored) const;

  [[nodiscard]] const AoEffectParams& params() const { return params_; }

 private:
  AoEffectParams params_;
};

extern template class AoEffectTwin<float>;
extern template class AoEffectTwin<double>;

// Texel-wise conversion between precisions (float GPU read-backs into the double twin).
template <typename To, typename From>
[[nodiscard]] TexelGrid<To> convertAoGrid(const TexelGrid<From>& grid) {
  TexelGrid<To> out;
  out.width = grid.width;
  out.height = grid.height;
  out.texels.reserve(grid.texels.size());
  for (const auto& t : grid.texels) out.texels.push_back(To(t));
  return out;
}

}  // namespace fxt
