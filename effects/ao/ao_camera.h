// The camera as the AO shaders need it, with no dependency on scenes/: the projection that
// turns a pixel and its depth back into a camera-space point (exactly the G-buffer's pinhole),
// the near and far planes of an emulated depth buffer, and the rotation that brings the
// G-buffer's world-space normals into camera space.
#pragma once

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

namespace fxt {

struct AoCamera {
  double fovYDegrees = 60.0;  // vertical field of view, (0, 180)
  double nearPlane = 0.05;    // world units, (0, farPlane): device-depth emulation only
  double farPlane = 1000.0;   // world units, (nearPlane, 1e9]
  glm::dmat3 worldToCamera{1.0};  // rotation: camera-space n = worldToCamera * world-space n

  // (height / 2) / tan(fovY / 2): the pixel size of a unit-long object at unit depth.
  [[nodiscard]] double projScale(int imageHeight) const;
};

// From the camera's camera-to-world transform (its node's world matrix, as the G-buffer's
// pinhole uses it: only the rigid part counts, so a scaled parent does not change the rotation).
[[nodiscard]] AoCamera aoCamera(const glm::dmat4& cameraToWorld, double fovYDegrees,
                                double nearPlane, double farPlane);

// Throws fxt::Error naming the field when the camera cannot project (fov, planes, a rotation
// that is not one).
void validate(const AoCamera& camera);

}  // namespace fxt
