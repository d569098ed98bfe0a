// The time steps at which a moving node's world transform is handed to Embree. Embree
// interpolates between steps (translation and scale/skew linearly, rotation by slerp); this
// picks as many uniform steps over the shutter as it takes for that interpolation to follow
// the true motion (rotation arcs, hierarchies, keyframes) within a tolerance.
#pragma once

#include <vector>

#include "core/math.h"
#include "scenes/scene.h"

namespace fxt {

// An affine transform as Embree's quaternion decomposition: M = T * R * U, with U upper
// triangular (scale and skew) and R a rotation.
struct DecomposedTransform {
  dvec3 translation{0.0};
  dquat rotation{1.0, 0.0, 0.0, 0.0};
  glm::dmat3 upper{1.0};  // column-major; upper[c][r] is zero for r > c

  static DecomposedTransform fromMatrix(const dmat4& m);
  [[nodiscard]] dmat4 matrix() const;
};

// What Embree computes between two steps: lerp of translation and U, slerp of rotation.
DecomposedTransform interpolate(const DecomposedTransform& a, const DecomposedTransform& b, double s);

struct MotionSteps {
  double open = 0.0;   // frame time of the first step
  double close = 0.0;  // frame time of the last step
  std::vector<DecomposedTransform> steps;  // 1 (static) or more, uniform over [open, close]
  double maxDeviation = 0.0;  // world meters, the largest error of the interpolation found

  // The transform Embree uses at frame time t (clamped to [open, close]).
  [[nodiscard]] dmat4 at(double t) const;
};

struct MotionStepOptions {
  double relativeTolerance = 1e-4;  // of the object's world bounding-box diagonal
  int maxSteps = 129;  // Embree's limit (RTC_MAX_TIME_STEP_COUNT)
};

// `objectBoxMin/Max` bound the geometry in the node's object space; the deviation is measured
// at its corners. A node static over the shutter (or a zero exposure) gets one step at the
// shutter center.
MotionSteps planMotionSteps(const Scene& scene, int node, dvec3 objectBoxMin, dvec3 objectBoxMax,
                            const MotionStepOptions& options = {});

}  // namespace fxt
