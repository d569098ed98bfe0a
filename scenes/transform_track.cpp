#include "scenes/transform_track.h"

#include <algorithm>

#include "core/error.h"

namespace fxt {

dmat4 Trs::matrix() const {
  dmat4 m = glm::mat4_cast(glm::normalize(rotation));
  m[0] *= scale.x;
  m[1] *= scale.y;
  m[2] *= scale.z;
  m[3] = dvec4(translation, 1.0);
  return m;
}

namespace {

dvec3 blend(const dvec3& a, const dvec3& b, double s) { return a + (b - a) * s; }

dquat blend(const dquat& a, const dquat& b, double s) {
  // Shorter arc: q and -q are the same rotation.
  dquat bb = glm::dot(a, b) < 0.0 ? -b : b;
  return glm::normalize(glm::slerp(a, bb, s));
}

}  // namespace

template <typename T>
T Keyframes<T>::evaluate(double t) const {
  FXT_CHECK(!times.empty());
  FXT_CHECK_EQ(times.size(), values.size());
  if (t <= times.front()) return values.front();
  if (t >= times.back()) return values.back();
  auto it = std::upper_bound(times.begin(), times.end(), t);
  auto i = static_cast<std::size_t>(it - times.begin());  // times[i-1] <= t < times[i]
  if (interpolation == Interpolation::Step) return values[i - 1];
  const double s = (t - times[i - 1]) / (times[i] - times[i - 1]);
  return blend(values[i - 1], values[i], s);
}

template <typename T>
bool Keyframes<T>::changesWithin(double t0, double t1) const {
  if (times.size() < 2) return false;
  // Piecewise linear (or constant) between the values at t0, t1 and the keys inside: it is
  // constant on [t0, t1] exactly when all of those values are equal.
  const T a = evaluate(t0);
  if (evaluate(t1) != a) return true;
  for (std::size_t i = 0; i < times.size(); ++i) {
    if (times[i] > t0 && times[i] < t1 && values[i] != a) return true;
  }
  return false;
}

template struct Keyframes<dvec3>;
template struct Keyframes<dquat>;

dvec3 TransformTrack::translationAt(double t) const {
  const dvec3 keyed = translationKeys.empty() ? rest.translation : translationKeys.evaluate(t);
  return keyed + linearVelocity * (t - referenceTime);
}

bool TransformTrack::linearPartConstant() const {
  return rotationKeys.times.size() <= 1 && scaleKeys.times.size() <= 1 && angularVelocity == dvec3(0.0);
}

Trs TransformTrack::evaluate(double t) const {
  Trs pose = rest;
  pose.translation = translationAt(t);
  if (!rotationKeys.empty()) pose.rotation = rotationKeys.evaluate(t);
  if (!scaleKeys.empty()) pose.scale = scaleKeys.evaluate(t);
  const double dt = t - referenceTime;
  const double rate = glm::length(angularVelocity);
  if (rate > 0.0) {
    pose.rotation = glm::normalize(glm::angleAxis(rate * dt, angularVelocity / rate) * pose.rotation);
  }
  return pose;
}

bool TransformTrack::isStaticWithin(double t0, double t1) const {
  if (t1 > t0 && (linearVelocity != dvec3(0.0) || angularVelocity != dvec3(0.0))) return false;
  return !translationKeys.changesWithin(t0, t1) && !rotationKeys.changesWithin(t0, t1) &&
         !scaleKeys.changesWithin(t0, t1);
}

bool TransformTrack::orientationStaticWithin(double t0, double t1) const {
  if (t1 > t0 && angularVelocity != dvec3(0.0)) return false;
  return !rotationKeys.changesWithin(t0, t1) && !scaleKeys.changesWithin(t0, t1);
}

}  // namespace fxt
