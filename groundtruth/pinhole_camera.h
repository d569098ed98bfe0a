// The scene camera at one frame time: primary rays through pixel centers, and the inverse,
// projecting world points to pixel coordinates (x right, y down, row 0 at the top).
#pragma once

#include "core/math.h"
#include "scenes/scene.h"

namespace fxt {

struct Ray {
  dvec3 origin;
  dvec3 direction;  // unit length
};

class PinholeCamera {
 public:
  PinholeCamera(const Scene& scene, double frameTime);

  // Ray through image point (px, py) in pixels; pixel (x, y) has its center at (x+.5, y+.5).
  [[nodiscard]] Ray ray(double px, double py) const;
  // Linear depth -z_camera of a world point (may be <= 0 behind the camera).
  [[nodiscard]] double linearDepth(const dvec3& world) const;
  // Pixel coordinates of a world point. Points at or behind the camera plane are projected
  // as if at depth `minDepth`, so the result stays finite.
  [[nodiscard]] dvec2 project(const dvec3& world) const;
  // Pixel coordinates of a direction (a point at infinity: the sky).
  [[nodiscard]] dvec2 projectDirection(const dvec3& direction) const;

  // The same projection in two steps, for marching along a ray: world to camera space (x right,
  // y up, looking down -z), then camera space to pixels (the minDepth rule as in project()).
  [[nodiscard]] dvec3 toCameraSpace(const dvec3& world) const {
    return glm::transpose(axes_) * (world - position_);
  }
  [[nodiscard]] dvec3 directionToCameraSpace(const dvec3& direction) const {
    return glm::transpose(axes_) * direction;
  }
  [[nodiscard]] dvec2 cameraSpaceToPixels(const dvec3& c) const { return toPixels(c); }

  [[nodiscard]] const dvec3& position() const { return position_; }
  [[nodiscard]] double focalPixels() const { return focal_; }  // (height/2) / tan(fov_y/2)
  [[nodiscard]] dvec3 forward() const { return -axes_[2]; }

 private:
  [[nodiscard]] dvec2 toPixels(const dvec3& cameraSpace) const;

  dvec3 position_;
  glm::dmat3 axes_;  // world-space camera x, y, z (orthonormal)
  double focal_;
  double halfWidth_;
  double halfHeight_;
  double minDepth_;
};

}  // namespace fxt
