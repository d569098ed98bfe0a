// Shared pieces of the AO effect tests: real G-buffers of the built-in scenes as the AO reads
// them (with the scene camera), synthetic depth and normal fields in camera space, analytic
// planes seen through the same pinhole, and texel comparison in ULPs.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <string>

#include "effects/ao/ao_inputs.h"
#include "effects_test_support.h"
#include "groundtruth/gbuffer.h"
#include "scenes/scene_library.h"

namespace fxt::testing {

inline AoCamera sceneAoCamera(const Scene& s) {
  return aoCamera(s.worldTransform(s.camera.node, s.shutter.center), s.camera.fovYDegrees,
                  s.camera.nearPlane, s.camera.farPlane);
}

// The G-buffer of built-in `scene` at width x height, as the AO reads it.
inline AoEffectInputs sceneAoInputs(const std::string& scene, int width, int height) {
  Scene s = loadScene(scene);
  s.resolution = {width, height};
  EmbreeDevice device;
  RayScene rays(s, device);
  return aoEffectInputs(renderGBuffer(rays), sceneAoCamera(s));
}

struct AoField {
  std::function<float(int, int)> depth = [](int, int) { return 2.0f; };
  std::function<glm::vec3(int, int)> normal = [](int, int) { return glm::vec3(0.0f, 0.0f, 1.0f); };
};

inline AoEffectInputs syntheticAoInputs(int width, int height, const AoField& f,
                                        const AoCamera& camera = {}) {
  AoEffectInputs in{TexelGrid<float>(width, height), TexelGrid<glm::vec3>(width, height), camera};
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      in.depth.at(x, y) = f.depth(x, y);
      in.normals.at(x, y) = f.normal(x, y);
    }
  }
  return in;
}

// The plane through camera-space `point` with unit camera-space `normal`, as the G-buffer's
// pinhole sees it at width x height: linear depth along each pixel center's ray (+inf where the
// ray misses it), the plane's normal turned towards the camera.
inline AoField planeField(const glm::dvec3& point, const glm::dvec3& normal, const AoCamera& camera,
                          int width, int height) {
  const double f = camera.projScale(height);
  const glm::dvec3 n = glm::dot(normal, point) > 0.0 ? -normal : normal;
  AoField field;
  field.depth = [=](int x, int y) {
    const glm::dvec3 d((x + 0.5 - 0.5 * width) / f, (0.5 * height - (y + 0.5)) / f, -1.0);
    const double t = glm::dot(point, n) / glm::dot(d, n);
    return t > 0.0 ? static_cast<float>(t) : std::numeric_limits<float>::infinity();
  };
  field.normal = [=](int, int) { return glm::vec3(n); };
  return field;
}

// ULP distance that counts +0 and -0 as equal (GLSL's max(-0, 0) may return either).
template <typename Texel>
std::int64_t texelUlps(const Texel& a, const Texel& b, int channels) {
  std::int64_t worst = 0;
  for (int k = 0; k < channels; ++k) worst = std::max(worst, ulpDistance(a[k], b[k]));
  return worst;
}
inline std::int64_t texelUlps(float a, float b, int) { return ulpDistance(a, b); }

struct GridDifference {
  std::size_t texels = 0;    // texels that differ at all
  std::int64_t worstUlps = 0;
  std::string first;         // "(x, y): gpu ... twin ..."
};

// Compares the w x h region at (x0, y0) of two grids, the first `channels` channels.
template <typename Texel>
GridDifference compareRegion(const TexelGrid<Texel>& gpu, const TexelGrid<Texel>& twin, int channels,
                             int x0 = 0, int y0 = 0, int w = -1, int h = -1) {
  EXPECT_EQ(gpu.width, twin.width);
  EXPECT_EQ(gpu.height, twin.height);
  if (w < 0) w = gpu.width;
  if (h < 0) h = gpu.height;
  GridDifference d;
  for (int y = y0; y < y0 + h; ++y) {
    for (int x = x0; x < x0 + w; ++x) {
      const std::int64_t ulps = texelUlps(gpu.at(x, y), twin.at(x, y), channels);
      if (ulps == 0) continue;
      if (d.texels++ == 0) {
        if constexpr (std::is_same_v<Texel, float>) {
          d.first = fmt::format("({}, {}): gpu {} twin {}", x, y, gpu.at(x, y), twin.at(x, y));
        } else {
          d.first = fmt::format("({}, {}): gpu ({}) twin ({})", x, y,
                                fmt::join(&gpu.at(x, y)[0], &gpu.at(x, y)[0] + channels, ", "),
                                fmt::join(&twin.at(x, y)[0], &twin.at(x, y)[0] + channels, ", "));
        }
      }
      d.worstUlps = std::max(d.worstUlps, ulps);
    }
  }
  return d;
}

}  // namespace fxt::testing
