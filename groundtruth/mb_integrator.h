// Ray-traced motion blur at pixel centers (DESIGN.md's C(x)): the shutter average of
// mb_estimator.h fed by primary rays at the sampled times (camera and Embree geometry both at
// time t), shaded exactly as the sharp frame. In parallel over image tiles. Output images carry
// mb.R/G/B, mb.stderr (the max over channels), mb.stderr.R/G/B and mb.samples.
#pragma once

#include <cstdint>
#include <optional>

#include "core/image.h"
#include "groundtruth/mb_estimator.h"
#include "groundtruth/motion_footprint.h"
#include "groundtruth/pinhole_camera.h"
#include "groundtruth/ray_scene.h"
#include "groundtruth/surface.h"
#include "scenes/node_origin.h"

namespace fxt {

namespace mbchannel {
inline constexpr const char* kColor[3] = {"mb.R", "mb.G", "mb.B"};  // linear RGB
// The standard error of the worst channel: what the adaptive stop compares with the target.
inline constexpr const char* kStderr = "mb.stderr";
inline constexpr const char* kStderrChannel[3] = {"mb.stderr.R", "mb.stderr.G", "mb.stderr.B"};
inline constexpr const char* kSamples = "mb.samples";  // shutter times
}  // namespace mbchannel

struct MbStats {
  std::uint64_t rays = 0;
  double seconds = 0.0;
  // Pixels no moving geometry can reach under a static camera (motion_footprint.h): the sharp
  // frame's color exactly, from one ray, with stderr 0 and mb.samples = 1.
  std::uint64_t stillPixels = 0;
};

struct MbResult {
  Image image;
  MbStats stats;
};

class MotionBlurIntegrator {
 public:
  // `rays` must be built from a scene with the settings' shutter (withMbShutter).
  MotionBlurIntegrator(const RayScene& rays, MbSettings settings);

  // L(x, t): the color the camera sees through image point (px, py) at frame time t, shaded
  // by the sharp frame's shade() (the background where the ray hits nothing).
  [[nodiscard]] vec3 radiance(double px, double py, double frameTime) const;
  // C at image point (px, py): the shutter average with its standard error.
  [[nodiscard]] MbEstimate estimate(double px, double py, std::uint32_t pixelSeed,
                                    std::uint64_t* rays = nullptr) const;
  // Every pixel center of the scene's image. Bit-identical for any thread count. Under a
  // static camera, pixels whose ray meets no moving instance's swept box before its static hit
  // are not integrated: they see one surface at every time, so C is their sharp color exactly.
  [[nodiscard]] MbResult render() const;

  // The per-pixel seed: decorrelates the pixels' time samples (and differs from AO's).
  static std::uint32_t pixelSeed(std::uint32_t seed, int x, int y);

 private:
  [[nodiscard]] Ray cameraRay(double px, double py, double frameTime) const;
  [[nodiscard]] vec3 radiance(const Ray& ray, double frameTime) const;
  // The exact answer where nothing moving can be seen through (px, py); nullopt elsewhere.
  [[nodiscard]] std::optional<MbEstimate> stillPixel(double px, double py) const;

  const RayScene& rays_;
  MbSettings settings_;
  StaticNormals normals_;  // every sample's hit is shaded
  // The camera when it is static over the shutter: one for every sample, as in the sharp frame.
  std::optional<PinholeCamera> fixedCamera_;
  // A camera that only translates over the shutter (a pan, a dolly): the camera at the shutter
  // center, whose axes, and so a pixel's ray direction, are those of every sample's camera,
  // and the origin over time (the bits of worldTransform(camera, t)[3]). The same bits as a
  // camera built per sample, but for the sign of an axis component that is exactly zero: the
  // per-sample product adds translation * 0 to it, whose sign follows the translation's.
  struct TranslatingCamera {
    PinholeCamera center;
    NodeOrigin origin;
  };
  std::optional<TranslatingCamera> translatingCamera_;
  // Where moving geometry can be; only with a fixed camera (else every pixel moves).
  std::optional<MotionFootprint> footprint_;
};

}  // namespace fxt
