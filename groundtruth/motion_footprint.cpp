#include "groundtruth/motion_footprint.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/error.h"

namespace fxt {

namespace {

std::array<dvec3, 8> corners(const dvec3& lo, const dvec3& hi) {
  std::array<dvec3, 8> c;
  for (std::size_t i = 0; i < 8; ++i) {
    c[i] = {(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z};
  }
  return c;
}

// The ray meets the box at some distance in [0, distance).
bool entersBefore(const Box& box, const Ray& ray, double distance) {
  double t0 = 0.0, t1 = distance;
  for (int a = 0; a < 3; ++a) {
    const double o = ray.origin[a], d = ray.direction[a];
    if (d == 0.0) {
      if (o < box.lo[a] || o > box.hi[a]) return false;
      continue;
    }
    double ta = (box.lo[a] - o) / d, tb = (box.hi[a] - o) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return t0 < distance;
}

}  // namespace

Box MotionFootprint::sweep(const MotionSteps& steps, const dvec3& objectMin, const dvec3& objectMax,
                           int samples) {
  FXT_CHECK(!steps.steps.empty() && samples >= 1);
  const auto box = corners(objectMin, objectMax);
  Box swept;
  double slack = 0.0;
  for (const auto& p : box) swept.extend(dvec3(steps.steps.front().matrix() * dvec4(p, 1.0)));
  for (std::size_t k = 0; k + 1 < steps.steps.size(); ++k) {
    const DecomposedTransform& a = steps.steps[k];
    const DecomposedTransform& b = steps.steps[k + 1];
    // A corner moves as c(s) = T(s) + R(s) U(s) p: T and U linear in s, R a slerp turning at
    // the constant rate theta. So |c''| <= 2 theta |dU p| + theta^2 max|U p|, and between two
    // samples h apart the path strays at most h^2/8 |c''| from their chord, which the box of
    // the samples holds. (A translation strays not at all.)
    const double theta = 2.0 * std::acos(std::min(1.0, std::abs(glm::dot(a.rotation, b.rotation))));
    const double h = 1.0 / samples;
    for (const auto& p : box) {
      const dvec3 qa = a.upper * p, qb = b.upper * p;
      const double curvature =
          2.0 * theta * glm::length(qb - qa) + theta * theta * std::max(glm::length(qa), glm::length(qb));
      slack = std::max(slack, h * h / 8.0 * curvature);
    }
    for (int j = 1; j <= samples; ++j) {
      const dmat4 m = interpolate(a, b, static_cast<double>(j) / samples).matrix();
      for (const auto& p : box) swept.extend(dvec3(m * dvec4(p, 1.0)));
    }
  }
  // Embree transforms in float: 64 ulps of the largest coordinate, and a floor near the origin.
  const dvec3 reach = glm::max(glm::abs(swept.lo), glm::abs(swept.hi));
  const double magnitude = std::max({reach.x, reach.y, reach.z});
  slack += 1e-5 + magnitude * 0x1p-17;
  swept.lo -= dvec3(slack);
  swept.hi += dvec3(slack);
  return swept;
}

MotionFootprint::MotionFootprint(const RayScene& rays) {
  const Scene& scene = rays.scene();
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    const MotionSteps& steps = rays.motion(static_cast<int>(i));
    if (steps.steps.size() < 2) continue;  // static over the shutter
    const Mesh& mesh = scene.meshes[static_cast<std::size_t>(scene.instances[i].mesh)];
    Box object;
    for (const auto& p : mesh.positions) object.extend(dvec3(p));
    boxes_.push_back(sweep(steps, object.lo, object.hi));
  }
}

bool MotionFootprint::reaches(const Ray& ray, double distance) const {
  for (const Box& box : boxes_) {
    if (entersBefore(box, ray, distance)) return true;
  }
  return false;
}

}  // namespace fxt
