// Height-field AO: the same V_r as the ray-traced truth, but against what the G-buffer alone
// knows ("what a perfect screen-space method could know"). Each pixel's surface is its tangent
// plane (G-buffer position and normal), infinitely thick behind, as screen-space AO assumes;
// a direction is blocked where its ray passes behind the plane of the pixel it projects into;
// rays that leave the image are unblocked.
//
// Two ways to find where a ray first goes behind a plane: Embree against the occluder's
// boundary as triangles (heightfield_mesh.h, the default), or the march of earlier versions,
// testing points every half pixel (kept as the reference: as its steps shrink it converges to
// the mesh's answer, about linearly in the step; at half a pixel it misses thin passages and
// reads V some 0.7% high on cornell-box, see docs/ground-truth-statistics.md).
#pragma once

#include <memory>
#include <vector>

#include "core/image.h"
#include "groundtruth/ao_integrator.h"
#include "groundtruth/heightfield_mesh.h"
#include "groundtruth/pinhole_camera.h"

namespace fxt {

class HeightFieldAo {
 public:
  enum class Method {
    Mesh,   // Embree finds the ray's first crossing of the occluder's boundary
    March,  // points every 1 / stepsPerPixel pixels along the ray: the reference
  };
  // `gbuffer` is renderGBuffer's image of `scene`.
  HeightFieldAo(const Image& gbuffer, const Scene& scene, AoSettings settings, Method method = Method::Mesh,
                double stepsPerPixel = 2.0);

  [[nodiscard]] AoEstimate estimate(int x, int y, std::uint64_t* steps = nullptr) const;
  // stats.rays counts rays (Mesh) or march steps (March).
  [[nodiscard]] AoResult render() const;

 private:
  // `packet`: for Method::Mesh, one per thread.
  void estimate(AoEstimator& estimator, RayPacket* packet, int x, int y, AoEstimate& e, std::uint64_t* steps) const;

  // One pixel's plane as the march tests it.
  struct Plane {
    dvec3 q, n;     // G-buffer position and normal (floats, widened)
    double offset;  // rayOffset(q): how far behind the plane a point must be to be blocked
    bool sky;
  };
  struct Ray {
    dvec3 origin, direction, c0, cd;  // world, and camera space (linear along the ray)
    double rmax;
    int count;  // steps of at most 1 / stepsPerPixel pixels
    int startPixel;
  };

  [[nodiscard]] Ray marchRay(const dvec3& origin, const dvec3& direction, double rmax, int startPixel) const;
  // The reference's step i: 1 blocked, -1 left the screen or the camera plane, 0 go on.
  [[nodiscard]] int step(const Ray& ray, int i) const;
  [[nodiscard]] double march(const Ray& ray, std::uint64_t& steps) const;

  const Image& gbuffer_;
  const Scene& scene_;
  AoSettings settings_;
  Method method_;
  double stepsPerPixel_;
  PinholeCamera camera_;
  int width_, height_;
  std::span<const float> depth_;
  std::vector<Plane> planes_;
  std::unique_ptr<HeightFieldMesh> mesh_;
};

}  // namespace fxt
