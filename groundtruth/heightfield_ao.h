// Height-field AO: the same V_r as the ray-traced truth, but against what the G-buffer alone
// knows ("what a perfect screen-space method could know"). Each pixel's surface is its tangent
// plane (G-buffer position and normal), infinitely thick behind, as screen-space AO assumes;
// a direction is blocked where its ray passes behind the plane of the pixel it projects into.
// Rays march in steps of at most half a pixel and end, unblocked, at the image border.
#pragma once

#include "core/image.h"
#include "groundtruth/ao_integrator.h"
#include "groundtruth/pinhole_camera.h"

namespace fxt {

class HeightFieldAo {
 public:
  // `gbuffer` is renderGBuffer's image of `scene`.
  HeightFieldAo(const Image& gbuffer, const Scene& scene, AoSettings settings);

  [[nodiscard]] AoEstimate estimate(int x, int y, std::uint64_t* steps = nullptr) const;
  void estimate(AoEstimator& estimator, int x, int y, AoEstimate& e, std::uint64_t* steps) const;
  [[nodiscard]] AoResult render() const;  // stats.rays counts march steps

 private:
  [[nodiscard]] double hitDistance(const dvec3& origin, const dvec3& direction, double rmax,
                                   int startPixel, std::uint64_t& steps) const;

  const Image& gbuffer_;
  const Scene& scene_;
  AoSettings settings_;
  PinholeCamera camera_;
  int width_, height_;
  std::span<const float> depth_, position_[3], normal_[3];
};

}  // namespace fxt
