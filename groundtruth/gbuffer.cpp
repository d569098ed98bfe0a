#include "groundtruth/gbuffer.h"

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/memory_estimate.h"
#include "core/progress.h"
#include "core/timer.h"
#include "groundtruth/pinhole_camera.h"
#include "groundtruth/surface.h"

namespace fxt {

namespace {

// Channels as raw spans, filled per pixel.
struct Planes {
  std::span<float> color[3], depth, position[3], normal[3], object, primitive, velocity[2];

  explicit Planes(Image& image) {
    for (int c = 0; c < 3; ++c) color[c] = image.addChannel(gbuffer::kColor[c]);
    depth = image.addChannel(gbuffer::kDepth);
    for (int c = 0; c < 3; ++c) position[c] = image.addChannel(gbuffer::kPosition[c]);
    for (int c = 0; c < 3; ++c) normal[c] = image.addChannel(gbuffer::kNormal[c]);
    object = image.addChannel(gbuffer::kObjectId);
    primitive = image.addChannel(gbuffer::kPrimitiveId);
    for (int c = 0; c < 2; ++c) velocity[c] = image.addChannel(gbuffer::kVelocity[c]);
  }
};

}  // namespace

Image renderGBuffer(const RayScene& rays, GBufferStats* stats) {
  requireMemory(gbufferMemory(rays.scene().resolution));  // refused up front, not by bad_alloc
  const Scene& scene = rays.scene();
  const int width = scene.resolution.x;
  const int height = scene.resolution.y;
  Image image(width, height);
  Planes planes(image);
  Stopwatch watch;

  const double tc = scene.shutter.center;
  const bool moving = scene.shutter.exposure > 0.0;
  const PinholeCamera camera(scene, tc);
  const PinholeCamera cameraOpen(scene, scene.shutter.open());
  const PinholeCamera cameraClose(scene, scene.shutter.close());
  // The true motion of every instance at both shutter ends (not Embree's interpolation).
  std::vector<dmat4> worldOpen, worldClose;
  for (const auto& inst : scene.instances) {
    worldOpen.push_back(scene.worldTransform(inst.node, scene.shutter.open()));
    worldClose.push_back(scene.worldTransform(inst.node, scene.shutter.close()));
  }

  Progress progress(fmt::format("gbuffer {}", scene.name), static_cast<std::uint64_t>(height));
  tbb::parallel_for(tbb::blocked_range<int>(0, height), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y < rows.end(); ++y) {
      for (int x = 0; x < width; ++x) {
        const std::size_t i = image.index(x, y);
        const Ray ray = camera.ray(x + 0.5, y + 0.5);
        const auto hit = rays.intersect(ray.origin, ray.direction, tc);
        dvec2 velocity(0.0);
        if (!hit) {
          for (int c = 0; c < 3; ++c) planes.color[c][i] = scene.background[c];
          planes.depth[i] = kInfinity;
          planes.object[i] = planes.primitive[i] = -1.0f;
          if (moving) {
            velocity = 0.5 * (cameraClose.projectDirection(ray.direction) -
                              cameraOpen.projectDirection(ray.direction));
          }
        } else {
          const SurfacePoint s = evaluateSurface(rays, *hit, ray.origin, ray.direction, tc);
          const vec3 color = shade(scene, s);
          for (int c = 0; c < 3; ++c) {
            planes.color[c][i] = color[c];
            planes.position[c][i] = static_cast<float>(s.position[c]);
            planes.normal[c][i] = static_cast<float>(s.normal[c]);
          }
          planes.depth[i] = static_cast<float>(camera.linearDepth(s.position));
          planes.object[i] = static_cast<float>(s.instance);
          planes.primitive[i] = static_cast<float>(s.primitive);
          if (moving) {
            const auto k = static_cast<std::size_t>(s.instance);
            const dvec3 p0(worldOpen[k] * dvec4(s.objectPosition, 1.0));
            const dvec3 p1(worldClose[k] * dvec4(s.objectPosition, 1.0));
            velocity = 0.5 * (cameraClose.project(p1) - cameraOpen.project(p0));
          }
        }
        planes.velocity[0][i] = static_cast<float>(velocity.x);
        planes.velocity[1][i] = static_cast<float>(velocity.y);
      }
      progress.advance();
    }
  });
  progress.finish();

  auto& meta = image.metadata();
  meta["scene"] = scene.name;
  meta["kind"] = "gbuffer";
  meta["resolution"] = fmt::format("{}x{}", width, height);
  meta["shutter.center"] = fmt::format("{}", scene.shutter.center);
  meta["shutter.exposure"] = fmt::format("{}", scene.shutter.exposure);
  meta["camera.fov_y_deg"] = fmt::format("{}", scene.camera.fovYDegrees);
  meta["camera.near"] = fmt::format("{}", scene.camera.nearPlane);
  meta["camera.far"] = fmt::format("{}", scene.camera.farPlane);
  meta["velocity.convention"] = "pixels, x right, y down, (p(c+e/2) - p(c-e/2)) / 2";
  meta["version.fxtruth"] = FXTRUTH_VERSION;
  meta["version.embree"] = EmbreeDevice::version();
  if (stats) {
    stats->rays = static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height);
    stats->seconds = watch.seconds();
  }
  return image;
}

}  // namespace fxt
