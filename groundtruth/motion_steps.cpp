#include "groundtruth/motion_steps.h"

#include <spdlog/spdlog.h>

#include <array>

#include "core/error.h"

namespace fxt {

DecomposedTransform DecomposedTransform::fromMatrix(const dmat4& m) {
  // Gram-Schmidt QR of the linear part: A = Q U, Q orthonormal, U upper triangular.
  const glm::dmat3 a(m);
  DecomposedTransform d;
  glm::dmat3 q;
  glm::dmat3& u = d.upper;
  u = glm::dmat3(0.0);
  u[0][0] = glm::length(a[0]);
  FXT_CHECK_MSG(u[0][0] > 0.0, "singular transform");
  q[0] = a[0] / u[0][0];
  u[1][0] = glm::dot(q[0], a[1]);
  dvec3 c1 = a[1] - u[1][0] * q[0];
  u[1][1] = glm::length(c1);
  FXT_CHECK_MSG(u[1][1] > 0.0, "singular transform");
  q[1] = c1 / u[1][1];
  u[2][0] = glm::dot(q[0], a[2]);
  u[2][1] = glm::dot(q[1], a[2]);
  dvec3 c2 = a[2] - u[2][0] * q[0] - u[2][1] * q[1];
  u[2][2] = glm::length(c2);
  FXT_CHECK_MSG(u[2][2] > 0.0, "singular transform");
  q[2] = c2 / u[2][2];
  if (glm::determinant(q) < 0.0) {  // a mirror: keep Q a rotation, put the sign into U
    q[2] = -q[2];
    u[2][2] = -u[2][2];
  }
  d.rotation = glm::normalize(glm::quat_cast(q));
  d.translation = dvec3(m[3]);
  return d;
}

dmat4 DecomposedTransform::matrix() const {
  const glm::dmat3 linear = glm::mat3_cast(rotation) * upper;
  dmat4 m(linear);
  m[3] = dvec4(translation, 1.0);
  return m;
}

DecomposedTransform interpolate(const DecomposedTransform& a, const DecomposedTransform& b,
                                double s) {
  DecomposedTransform d;
  d.translation = a.translation + (b.translation - a.translation) * s;
  d.upper = a.upper + (b.upper - a.upper) * s;
  const dquat qb = glm::dot(a.rotation, b.rotation) < 0.0 ? -b.rotation : b.rotation;
  d.rotation = glm::normalize(glm::slerp(a.rotation, qb, s));
  return d;
}

dmat4 MotionSteps::at(double t) const {
  FXT_CHECK(!steps.empty());
  if (steps.size() == 1 || t <= open) return steps.front().matrix();
  if (t >= close) return steps.back().matrix();
  const double x = (t - open) / (close - open) * static_cast<double>(steps.size() - 1);
  const auto i = std::min(static_cast<std::size_t>(x), steps.size() - 2);
  return interpolate(steps[i], steps[i + 1], x - static_cast<double>(i)).matrix();
}

MotionSteps planMotionSteps(const Scene& scene, int node, dvec3 boxMin, dvec3 boxMax,
                            const MotionStepOptions& options) {
  const double t0 = scene.shutter.open();
  const double t1 = scene.shutter.close();
  MotionSteps plan;
  if (!(t1 > t0) || scene.nodeStaticWithin(node, t0, t1)) {
    plan.open = plan.close = scene.shutter.center;
    plan.steps = {DecomposedTransform::fromMatrix(scene.worldTransform(node, scene.shutter.center))};
    return plan;
  }
  std::array<dvec3, 8> corners;
  for (int i = 0; i < 8; ++i) {
    corners[static_cast<std::size_t>(i)] = {(i & 1) ? boxMax.x : boxMin.x,
                                            (i & 2) ? boxMax.y : boxMin.y,
                                            (i & 4) ? boxMax.z : boxMin.z};
  }
  const dmat4 center = scene.worldTransform(node, scene.shutter.center);
  dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
  for (const auto& c : corners) {
    const dvec3 w(center * dvec4(c, 1.0));
    lo = glm::min(lo, w);
    hi = glm::max(hi, w);
  }
  const double tolerance = options.relativeTolerance * std::max(glm::length(hi - lo), 1e-9);

  plan.open = t0;
  plan.close = t1;
  // 3, 5, 9, ... steps: each set contains the previous one and the shutter center.
  for (int count = 3;; count = 2 * count - 1) {
    plan.steps.clear();
    for (int i = 0; i < count; ++i) {
      const double t = t0 + (t1 - t0) * i / (count - 1);
      auto d = DecomposedTransform::fromMatrix(scene.worldTransform(node, t));
      // Consecutive quaternions in one hemisphere, so each slerp takes the short way.
      if (!plan.steps.empty() && glm::dot(plan.steps.back().rotation, d.rotation) < 0.0) {
        d.rotation = -d.rotation;
      }
      plan.steps.push_back(d);
    }
    plan.maxDeviation = 0.0;
    for (int i = 0; i + 1 < count; ++i) {
      for (double s : {0.25, 0.5, 0.75}) {
        const double t = t0 + (t1 - t0) * (i + s) / (count - 1);
        const dmat4 approx = interpolate(plan.steps[static_cast<std::size_t>(i)],
                                         plan.steps[static_cast<std::size_t>(i + 1)], s)
                                 .matrix();
        const dmat4 truth = scene.worldTransform(node, t);
        for (const auto& c : corners) {
          plan.maxDeviation = std::max(
              plan.maxDeviation, glm::length(dvec3(approx * dvec4(c, 1.0)) - dvec3(truth * dvec4(c, 1.0))));
        }
      }
    }
    if (plan.maxDeviation <= tolerance) break;
    if (2 * count - 1 > options.maxSteps) {
      spdlog::warn("node '{}': Embree's interpolation stays {:.3g} m off the true motion after "
                   "{} time steps (tolerance {:.3g} m): a step key or a fast orbit in the shutter",
                   scene.nodes[static_cast<std::size_t>(node)].name, plan.maxDeviation, count,
                   tolerance);
      break;
    }
  }
  return plan;
}

}  // namespace fxt
