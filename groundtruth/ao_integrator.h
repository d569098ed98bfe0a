// Ray-traced ambient occlusion at the G-buffer's hit points (DESIGN.md's V_r): the estimator
// of ao_estimator.h fed by Embree packets of one point's rays, in parallel over image tiles.
// Output images carry ao.V, ao.stderr and ao.samples; sky pixels have no value (NaN, with
// ao.samples = 0).
#pragma once

#include <cstdint>
#include <vector>

#include "core/image.h"
#include "groundtruth/ao_estimator.h"
#include "groundtruth/ray_scene.h"

namespace fxt {

namespace aochannel {
inline constexpr const char* kVisibility = "ao.V";
inline constexpr const char* kStderr = "ao.stderr";
inline constexpr const char* kSamples = "ao.samples";
}  // namespace aochannel

struct AoStats {
  std::uint64_t rays = 0;
  double seconds = 0.0;
};

struct AoResult {
  std::vector<Image> images;  // one per radius, in AoSettings::radii order
  AoStats stats;
};

class AmbientOcclusionIntegrator {
 public:
  // `packetWidth`: Embree packets of 8 or 16 rays; 0 picks 16 where the CPU has them natively
  // (measured faster there: bench/README.md). Results do not depend on it.
  AmbientOcclusionIntegrator(const RayScene& rays, AoSettings settings, int packetWidth = 0);

  // V at one surface point; `normal` is unit and faces the side the rays leave from.
  [[nodiscard]] AoEstimate estimate(const dvec3& position, const dvec3& normal,
                                    std::uint32_t pointSeed, std::uint64_t* rays = nullptr) const;
  // Every pixel of the scene's image, at the hit points of `gbuffer` (renderGBuffer of the
  // same RayScene: its positions and normals; sky where its depth is infinite), so the
  // primary rays are not traced twice. Bit-identical for any thread count.
  [[nodiscard]] AoResult render(const Image& gbuffer) const;
  // The same, rendering the G-buffer first.
  [[nodiscard]] AoResult render() const;

  // The ray origin offset along the normal: grows with the coordinates' magnitude, since a
  // float position 4 km from the origin is only known to about half a millimeter.
  static double rayOffset(const dvec3& position);
  // The per-pixel seed, shared by every estimator so they see the same directions.
  static std::uint32_t pixelSeed(std::uint32_t seed, int x, int y);

 private:
  const RayScene& rays_;
  AoSettings settings_;
  bool occlusionOnly_;  // one radius, hard cutoff: rtcOccluded answers it
  int packetWidth_;
};

}  // namespace fxt
