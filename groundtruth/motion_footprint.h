// Where moving geometry can be while the shutter is open: one conservative world-space box per
// moving instance, swept over the motion Embree actually traces (its interpolation between
// time steps). A static camera's ray that enters none of them before its static hit sees the
// same surface at every time, so its shutter average is the sharp frame's color, exactly.
#pragma once

#include <vector>

#include "groundtruth/pinhole_camera.h"
#include "groundtruth/ray_scene.h"

namespace fxt {

struct Box {
  dvec3 lo{std::numeric_limits<double>::max()};
  dvec3 hi{-std::numeric_limits<double>::max()};

  void extend(const dvec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
};

class MotionFootprint {
 public:
  explicit MotionFootprint(const RayScene& rays);

  // True when the ray enters a moving instance's swept box at a distance below `distance`
  // (+inf: the ray reaches the sky), i.e. something moving may be seen along it.
  [[nodiscard]] bool reaches(const Ray& ray, double distance) const;
  [[nodiscard]] const std::vector<Box>& boxes() const { return boxes_; }

  // Bounds of `steps`' interpolated motion applied to an object-space box: its corners sampled
  // at `samples` points per step interval, widened by the most a corner's path can bulge
  // between two samples (from a bound on its curvature), then by Embree's float error.
  static Box sweep(const MotionSteps& steps, const dvec3& objectMin, const dvec3& objectMax,
                   int samples = 32);

 private:
  std::vector<Box> boxes_;
};

}  // namespace fxt
