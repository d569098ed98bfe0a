// Production-format emulation on the way into the AO shaders (DESIGN.md, "G-buffer"): what a
// renderer's depth buffer (D24 or D32F, with the camera's near and far planes, standard or
// reversed z) and an 8-bit octahedral normal target would have stored for the G-buffer's exact
// values. Computed in double and rounded once, as the hardware rounds once.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "effects/ao/ao_settings.h"

namespace fxt {

// The device depth of linear depth z in [near, far]: standard d = far (z - near) / (z (far -
// near)), 0 at near and 1 at far; reversed 1 - that, computed as near (far - z) / (z (far -
// near)). z is clamped to [near, far] first.
[[nodiscard]] double deviceDepth(double z, double nearPlane, double farPlane, bool reversed);

// The clear value of the depth buffer, what sky pixels hold: 1 standard, 0 reversed.
[[nodiscard]] inline float depthClearValue(bool reversed) { return reversed ? 0.0f : 1.0f; }

// d in [0, 1] as `format` stores it and a shader reads it back: D24 the nearest of the 2^24 - 1
// UNORM steps, D32F the nearest float. (Linear is not a device format: a broken invariant.)
[[nodiscard]] float storedDepth(double d, DepthFormat format);

// The octahedral map (Meyer et al. 2010) of a unit normal into [0, 1]^2, each channel rounded to
// the nearest of 255 steps (an RG8 UNORM target). A normal the float path would replace (zero,
// tiny, huge, non-finite) encodes (0, 0, 1), as it would read there.
[[nodiscard]] glm::vec2 octahedralEncode8(const glm::dvec3& n);

}  // namespace fxt
