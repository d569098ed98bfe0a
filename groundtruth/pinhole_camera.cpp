#include "groundtruth/pinhole_camera.h"

#include "core/error.h"

namespace fxt {

PinholeCamera::PinholeCamera(const Scene& scene, double frameTime) {
  FXT_CHECK_MSG(scene.camera.node >= 0, "scene '{}' has no camera", scene.name);
  const dmat4 m = scene.worldTransform(scene.camera.node, frameTime);
  // Only the rigid part: a scaled parent must not change the field of view.
  const dvec3 x = glm::normalize(dvec3(m[0]));
  const dvec3 z = glm::normalize(glm::cross(x, dvec3(m[1])));
  const dvec3 y = glm::cross(z, x);
  axes_ = glm::dmat3(x, y, z);
  position_ = dvec3(m[3]);
  halfWidth_ = 0.5 * scene.resolution.x;
  halfHeight_ = 0.5 * scene.resolution.y;
  focal_ = halfHeight_ / std::tan(0.5 * glm::radians(scene.camera.fovYDegrees));
  minDepth_ = 1e-3 * scene.camera.nearPlane;
}

Ray PinholeCamera::ray(double px, double py) const {
  const dvec3 d((px - halfWidth_) / focal_, (halfHeight_ - py) / focal_, -1.0);
  return {position_, glm::normalize(axes_ * d)};
}

double PinholeCamera::linearDepth(const dvec3& world) const {
  return -glm::dot(world - position_, axes_[2]);
}

dvec2 PinholeCamera::toPixels(const dvec3& c) const {
  const double depth = std::max(-c.z, minDepth_);
  return {halfWidth_ + focal_ * c.x / depth, halfHeight_ - focal_ * c.y / depth};
}

dvec2 PinholeCamera::project(const dvec3& world) const {
  return toPixels(glm::transpose(axes_) * (world - position_));
}

dvec2 PinholeCamera::projectDirection(const dvec3& direction) const {
  return toPixels(glm::transpose(axes_) * direction);
}

}  // namespace fxt
