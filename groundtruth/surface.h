// What a ray hit is: the surface point in world and object space, the one normal every
// consumer uses (geometric, facing the ray), texture coordinates, and the deterministic
// shading of that point. Shared by the G-buffer and the ground-truth integrators.
#pragma once

#include <cstddef>
#include <vector>

#include "core/math.h"
#include "groundtruth/ray_scene.h"

namespace fxt {

struct SurfacePoint {
  dvec3 position;        // world space, the ray re-intersected with the triangle's plane in double
  dvec3 objectPosition;  // the same point in the instance's object space
  dvec3 normal;          // unit geometric normal, on the side the ray came from
  vec2 uv{0.0f};
  int instance = -1;
  int primitive = -1;
};

// `ray` is the one that produced `hit`. Embree's float barycentrics place points on large
// triangles millimeters off; the position is recomputed in double from the ray and the plane.
SurfacePoint evaluateSurface(const RayScene& rays, const RayHit& hit, const dvec3& rayOrigin,
                             const dvec3& rayDirection, double frameTime);

// base color (factor x texture) * (ambient + strength * max(n.l, 0)); no shadows.
vec3 shade(const Scene& scene, const SurfacePoint& point);

// shade(scene, evaluateSurface(...)), the same bits, from the normal and texture coordinates
// alone: no position in double and no inverse transform of a moving instance, which the
// motion-blur truth's every sample would pay for nothing.
vec3 shadeHit(const RayScene& rays, const RayHit& hit, const dvec3& rayDirection, double frameTime);

// The unit world-space normals of the triangles of static instances, made once as every hit
// makes its own (the same bits): the motion-blur truth shades every sample's hit, and that
// hit's transform, cross product, square root and divisions were 12% of its time on boombox
// (bench/README.md). 24 bytes a triangle of each static instance: instances past
// `maxTriangles` in all (24 MiB at the default) are left out and shaded per hit.
class StaticNormals {
 public:
  explicit StaticNormals(const RayScene& rays, std::size_t maxTriangles = std::size_t{1} << 20);
  // The triangle's normal before it is turned to face a ray, or nullptr where its instance
  // moves or was left out, or the triangle has no area.
  [[nodiscard]] const dvec3* find(int instance, int primitive) const;

 private:
  static constexpr std::size_t kNone = ~std::size_t{0};
  std::vector<std::size_t> first_;  // per instance: its first triangle's index, or kNone
  std::vector<dvec3> normals_;      // 0 where a triangle has no area
};

// shadeHit(rays, hit, rayDirection, frameTime), the same bits, the normal from `normals`
// where it has it.
vec3 shadeHit(const RayScene& rays, const StaticNormals& normals, const RayHit& hit, const dvec3& rayDirection,
              double frameTime);

}  // namespace fxt
