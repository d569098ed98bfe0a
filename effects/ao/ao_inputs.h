// What the AO reads, taken from an image by the G-buffer's channel names (effects never include
// groundtruth/: they meet through images), and what its input images then hold once the
// production formats are emulated (depth buffer, normal target). Input values the shaders will
// replace are counted, so that nothing is replaced silently.
#pragma once

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <cstddef>
#include <string>

#include "core/image.h"
#include "effects/ao/ao_camera.h"
#include "effects/ao/ao_settings.h"
#include "effects/texel_grid.h"

namespace fxt {

namespace aochannels {
inline constexpr const char* kDepth = "gbuffer.Z";  // linear depth -z_camera, +inf on sky
inline constexpr const char* kNormal[3] = {"normal.X", "normal.Y", "normal.Z"};  // world space
// What the effect writes: visibility in [0, 1] (1 = unoccluded; 1 on sky) and the mask of the
// pixels that have a surface (1) rather than sky (0), so comparisons can leave sky out.
inline constexpr const char* kVisibility = "ao.V";
inline constexpr const char* kMask = "ao.mask";
}  // namespace aochannels

struct AoEffectInputs {
  TexelGrid<float> depth;         // linear depth -z_camera, +inf on sky
  TexelGrid<glm::vec3> normals;   // camera space, as given (unit for a clean G-buffer)
  AoCamera camera;

  [[nodiscard]] int width() const { return depth.width; }
  [[nodiscard]] int height() const { return depth.height; }
};

// gbuffer.Z and normal.X/Y/Z of `gbuffer`, the normals rotated into camera space with
// `camera`. Throws fxt::Error naming a missing channel and the channels the image has.
[[nodiscard]] AoEffectInputs aoEffectInputs(const Image& gbuffer, const AoCamera& camera);

// Input values the passes replace or clip (docs/effects-ao.md, "Input policy").
struct AoInputHealth {
  std::size_t badDepth = 0;     // NaN (read as sky) or negative (read as depth 0) depths
  std::size_t badNormals = 0;   // surface normals that are zero or not finite (read as (0, 0, 1))
  std::size_t nearClipped = 0;  // emulated depth only: surfaces nearer than the near plane
                                //   (stored at the near plane)
  std::size_t farClipped = 0;   // emulated depth only: surfaces at or past the far plane, or
                                //   whose stored depth rounds to the clear value (read as sky)

  [[nodiscard]] bool clean() const { return badDepth + badNormals + nearClipped + farClipped == 0; }
  // "2 NaN or negative depths (...)": empty when clean.
  [[nodiscard]] std::string describe() const;
};

// What the depth and normal images hold for the shaders.
struct AoStoredInputs {
  TexelGrid<float> depth;         // linear depth (emulation off) or device depth in [0, 1]
  TexelGrid<glm::vec4> normals;   // xyz float, or octahedral in xy; empty with normals from depth
  AoInputHealth health;
};

// Emulates the settings' production formats (or passes the G-buffer's floats through).
[[nodiscard]] AoStoredInputs storeAoInputs(const AoEffectInputs& inputs,
                                           const AoEffectSettings& settings);

}  // namespace fxt
