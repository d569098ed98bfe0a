#include "effects/ao/ao_camera.h"

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <cmath>

#include "core/error.h"

namespace fxt {

double AoCamera::projScale(int imageHeight) const {
  return 0.5 * imageHeight / std::tan(0.5 * glm::radians(fovYDegrees));
}

AoCamera aoCamera(const glm::dmat4& cameraToWorld, double fovYDegrees, double nearPlane,
                  double farPlane) {
  // The same orthonormal frame as groundtruth's PinholeCamera: x from the matrix, z from x and
  // the matrix's y, y completing the frame.
  const glm::dvec3 x = glm::normalize(glm::dvec3(cameraToWorld[0]));
  const glm::dvec3 z = glm::normalize(glm::cross(x, glm::dvec3(cameraToWorld[1])));
  const glm::dvec3 y = glm::cross(z, x);
  AoCamera camera;
  camera.fovYDegrees = fovYDegrees;
  camera.nearPlane = nearPlane;
  camera.farPlane = farPlane;
  // The inverse of a rotation is its transpose: the camera axes become the rows.
  camera.worldToCamera = glm::transpose(glm::dmat3(x, y, z));
  return camera;
}

void validate(const AoCamera& c) {
  if (!(c.fovYDegrees > 0.0 && c.fovYDegrees < 180.0)) {
    throw makeError("ao camera: fov_y: {:g} degrees must be in (0, 180)", c.fovYDegrees);
  }
  if (!(c.nearPlane > 0.0 && c.nearPlane < c.farPlane && c.farPlane <= 1e9)) {
    throw makeError("ao camera: near {:g} and far {:g} must satisfy 0 < near < far <= 1e9",
                    c.nearPlane, c.farPlane);
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const double expected = i == j ? 1.0 : 0.0;
      const double product = glm::dot(c.worldToCamera[i], c.worldToCamera[j]);
      if (!(std::abs(product - expected) <= 1e-6)) {
        throw makeError("ao camera: world-to-camera is not a rotation (column {} . column {} = {:g})",
                        i, j, product);
      }
    }
  }
}

}  // namespace fxt
