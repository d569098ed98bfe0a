// How a node's local transform moves over frame time t (t in [0, 1] spans one frame):
// a rest pose, constant-rate motion, and keyframed channels (manifest keyframes or glTF
// animation), all evaluated exactly at any t.
#pragma once

#include <vector>

#include "core/math.h"

namespace fxt {

// Translation * Rotation * Scale, the glTF node convention.
struct Trs {
  dvec3 translation{0.0};
  dquat rotation{1.0, 0.0, 0.0, 0.0};  // glm order: w, x, y, z
  dvec3 scale{1.0};

  [[nodiscard]] dmat4 matrix() const;
};

enum class Interpolation { Linear, Step };

// One animated channel: keyframe times in frames (strictly increasing) and values. Before the
// first key it holds the first value, after the last the last one (glTF clamps the same way).
// Rotations interpolate by slerp along the shorter arc, as glTF specifies.
template <typename T>
struct Keyframes {
  std::vector<double> times;
  std::vector<T> values;
  Interpolation interpolation = Interpolation::Linear;

  [[nodiscard]] bool empty() const { return times.empty(); }
  [[nodiscard]] T evaluate(double t) const;
  // True when the channel's value changes anywhere in [t0, t1].
  [[nodiscard]] bool changesWithin(double t0, double t1) const;
};

struct TransformTrack {
  Trs rest;                    // the pose at t = referenceTime (keyed channels override it)
  double referenceTime = 0.5;  // frames; constant-rate motion is zero displacement here
  dvec3 linearVelocity{0.0};   // parent-space meters per frame
  dvec3 angularVelocity{0.0};  // parent-space axis * radians per frame, about the node origin
  Keyframes<dvec3> translationKeys;  // parent space, meters
  Keyframes<dquat> rotationKeys;
  Keyframes<dvec3> scaleKeys;

  [[nodiscard]] Trs evaluate(double t) const;
  // evaluate(t).translation alone, the same bits.
  [[nodiscard]] dvec3 translationAt(double t) const;
  // True when rotation and scale come out with the same bits at every t (no keys that could
  // change them, no spin): evaluate(t).matrix()'s first three columns are then one value.
  // Stricter than orientationStaticWithin, which takes keys of equal values as holding.
  [[nodiscard]] bool linearPartConstant() const;
  // True when the local transform is the same at every t in [t0, t1].
  [[nodiscard]] bool isStaticWithin(double t0, double t1) const;
  // True when rotation and scale are the same at every t in [t0, t1]: only the translation
  // may move.
  [[nodiscard]] bool orientationStaticWithin(double t0, double t1) const;
};

}  // namespace fxt
