// The G-buffer at the shutter center: one primary ray through each pixel center (no
// anti-aliasing, so shaders and ground truth see the same single surface per pixel).
#pragma once

#include "core/image.h"
#include "groundtruth/ray_scene.h"

namespace fxt {

// Channel names, shared with the effects through the EXR files.
namespace gbuffer {
inline constexpr const char* kColor[3] = {"color.R", "color.G", "color.B"};
inline constexpr const char* kDepth = "gbuffer.Z";  // linear depth -z_camera, +inf on sky
inline constexpr const char* kPosition[3] = {"position.X", "position.Y", "position.Z"};  // 0 on sky
inline constexpr const char* kNormal[3] = {"normal.X", "normal.Y", "normal.Z"};  // 0 on sky
inline constexpr const char* kObjectId = "id.object";        // instance index, -1 on sky
inline constexpr const char* kPrimitiveId = "id.primitive";  // triangle index, -1 on sky
// Half of the screen displacement over the exposure, in pixels, x right and y down:
// v = (p(c + e/2) - p(c - e/2)) / 2, camera and object motion included (DESIGN.md).
inline constexpr const char* kVelocity[2] = {"velocity.X", "velocity.Y"};
}  // namespace gbuffer

struct GBufferStats {
  std::uint64_t rays = 0;
  double seconds = 0.0;
};

// Renders at scene.resolution, in parallel over rows; the result does not depend on the
// thread count. Metadata names the scene, resolution, shutter and versions.
Image renderGBuffer(const RayScene& rays, GBufferStats* stats = nullptr);

}  // namespace fxt
