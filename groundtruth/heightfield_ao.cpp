#include "groundtruth/heightfield_ao.h"

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <optional>

#include "core/error.h"
#include "core/progress.h"
#include "core/timer.h"
#include "groundtruth/gbuffer.h"

namespace fxt {

namespace {
// One radius with a hard cutoff only asks whether anything is hit: Embree's occlusion query.
RayPacket::Query queryOf(const AoSettings& s) {
  return s.radii.size() == 1 && s.weighting != AoWeighting::Obscurance ? RayPacket::Query::Occluded
                                                                       : RayPacket::Query::Distance;
}
}  // namespace

HeightFieldAo::HeightFieldAo(const Image& gbuffer, const Scene& scene, AoSettings settings, Method method,
                             double stepsPerPixel)
    : gbuffer_(gbuffer),
      scene_(scene),
      settings_(std::move(settings)),
      method_(method),
      stepsPerPixel_(stepsPerPixel),
      camera_(scene, scene.shutter.center),
      width_(gbuffer.width()),
      height_(gbuffer.height()) {
  settings_.validate();
  FXT_CHECK_EQ(width_, scene.resolution.x);
  FXT_CHECK_EQ(height_, scene.resolution.y);
  depth_ = gbuffer.channel(gbuffer::kDepth);
  std::span<const float> position[3], normal[3];
  for (int c = 0; c < 3; ++c) {
    position[c] = gbuffer.channel(gbuffer::kPosition[c]);
    normal[c] = gbuffer.channel(gbuffer::kNormal[c]);
  }
  planes_.resize(depth_.size());
  for (std::size_t k = 0; k < planes_.size(); ++k) {
    Plane& p = planes_[k];
    p.q = dvec3(position[0][k], position[1][k], position[2][k]);
    p.n = dvec3(normal[0][k], normal[1][k], normal[2][k]);
    p.offset = AmbientOcclusionIntegrator::rayOffset(p.q);
    p.sky = !std::isfinite(depth_[k]);
  }
  FXT_CHECK(stepsPerPixel_ >= 1.0);
  if (method_ == Method::Mesh) {
    mesh_ = std::make_unique<HeightFieldMesh>(gbuffer, camera_,
                                              *std::max_element(settings_.radii.begin(), settings_.radii.end()));
  }
}

HeightFieldAo::Ray HeightFieldAo::marchRay(const dvec3& origin, const dvec3& direction, double rmax,
                                           int startPixel) const {
  Ray r;
  r.origin = origin;
  r.direction = direction;
  r.rmax = rmax;
  r.startPixel = startPixel;
  // Enough steps that consecutive points project at most 1 / stepsPerPixel pixels apart.
  const dvec2 a = camera_.project(origin);
  const dvec2 b = camera_.project(origin + direction * rmax);
  const double pixels = glm::length(b - a);
  // (At most 8192 per step per pixel: 16384 at the default, as before.)
  r.count = static_cast<int>(std::clamp(std::ceil(stepsPerPixel_ * pixels), 4.0, 8192.0 * stepsPerPixel_));
  // Camera-space position is linear along the ray: two vectors, no matrix per step.
  r.c0 = camera_.toCameraSpace(origin);
  r.cd = camera_.directionToCameraSpace(direction);
  return r;
}

int HeightFieldAo::step(const Ray& r, int i) const {
  const double s = r.rmax * i / r.count;
  const dvec3 c = r.c0 + r.cd * s;
  if (c.z >= 0.0) return -1;  // left through the camera plane
  const dvec2 px = camera_.cameraSpaceToPixels(c);
  if (px.x < 0.0 || px.y < 0.0 || px.x >= width_ || px.y >= height_) return -1;
  const int index = static_cast<int>(px.y) * width_ + static_cast<int>(px.x);
  if (index == r.startPixel) return 0;
  const Plane& plane = planes_[static_cast<std::size_t>(index)];
  if (plane.sky) return 0;  // nothing there
  const dvec3 p = r.origin + r.direction * s;
  return glm::dot(plane.n, p - plane.q) < -plane.offset ? 1 : 0;
}

double HeightFieldAo::march(const Ray& r, std::uint64_t& steps) const {
  for (int i = 1; i <= r.count; ++i) {
    ++steps;
    const int result = step(r, i);
    if (result > 0) return r.rmax * i / r.count;
    if (result < 0) return kInfinity;
  }
  return kInfinity;
}

AoEstimate HeightFieldAo::estimate(int x, int y, std::uint64_t* steps) const {
  AoEstimator estimator(settings_);
  std::optional<RayPacket> packet;
  if (mesh_) packet.emplace(mesh_->handle(), mesh_->native16(), queryOf(settings_));
  AoEstimate e;
  estimate(estimator, packet ? &*packet : nullptr, x, y, e, steps);
  return e;
}

void HeightFieldAo::estimate(AoEstimator& estimator, RayPacket* packet, int x, int y, AoEstimate& e,
                             std::uint64_t* steps) const {
  const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                        static_cast<std::size_t>(x);
  FXT_CHECK(std::isfinite(depth_[i]));
  const dvec3 p = planes_[i].q;
  const dvec3 n = glm::normalize(planes_[i].n);
  const dvec3 origin = p + n * AmbientOcclusionIntegrator::rayOffset(p);
  const double rmax = estimator.maxDistance();
  std::uint64_t local = 0;
  if (packet) {
    packet->setOrigin(vec3(origin), 0.0f, static_cast<float>(rmax));
    estimator.estimate(AmbientOcclusionIntegrator::pixelSeed(settings_.seed, x, y), glm::mat3(basisAround(n)),
                       [&](const DirectionLanes& d, int count, float* out) {
                         packet->trace(d, count, out);
                         local += static_cast<std::uint64_t>(count);
                       },
                       e);
    if (steps) *steps += local;
    return;
  }
  estimator.estimate(AmbientOcclusionIntegrator::pixelSeed(settings_.seed, x, y), glm::mat3(basisAround(n)),
                     [&](const DirectionLanes& d, int count, float* out) {
                       for (int k = 0; k < count; ++k) {
                         const Ray ray = marchRay(origin, dvec3(d.x[k], d.y[k], d.z[k]), rmax, static_cast<int>(i));
                         out[k] = static_cast<float>(march(ray, local));
                       }
                     },
                     e);
  if (steps) *steps += local;
}

AoResult HeightFieldAo::render() const {
  Stopwatch watch;
  AoResult result;
  std::vector<std::array<std::span<float>, 3>> planes;
  for (double r : settings_.radii) {
    Image& image = result.images.emplace_back(width_, height_);
    planes.push_back({image.addChannel(aochannel::kVisibility), image.addChannel(aochannel::kStderr),
                      image.addChannel(aochannel::kSamples)});
    auto& meta = image.metadata();
    meta["scene"] = scene_.name;
    meta["kind"] = "ao-heightfield";
    meta["ao.radius"] = fmt::format("{}", r);
    meta["ao.weighting"] = toString(settings_.weighting);
    meta["ao.sampler"] = toString(settings_.sampler);
    meta["ao.seed"] = std::to_string(settings_.seed);
    meta["ao.model"] = "tangent planes of the G-buffer, infinitely thick; unblocked off screen";
    meta["ao.method"] = method_ == Method::Mesh ? "Embree: first crossing of the occluder's boundary"
                                                : fmt::format("march, {} steps per pixel", stepsPerPixel_);
    meta["version.fxtruth"] = FXTRUTH_VERSION;
  }
  Progress progress(fmt::format("height-field ao {}", scene_.name), static_cast<std::uint64_t>(height_));
  std::atomic<std::uint64_t> total{0};
  tbb::parallel_for(tbb::blocked_range<int>(0, height_), [&](const tbb::blocked_range<int>& rows) {
    std::uint64_t steps = 0;
    AoEstimator estimator(settings_);
    std::optional<RayPacket> packet;
    if (mesh_) packet.emplace(mesh_->handle(), mesh_->native16(), queryOf(settings_));
    AoEstimate e;
    for (int y = rows.begin(); y < rows.end(); ++y) {
      for (int x = 0; x < width_; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                              static_cast<std::size_t>(x);
        if (!std::isfinite(depth_[i])) {
          for (auto& p : planes) p[0][i] = p[1][i] = std::numeric_limits<float>::quiet_NaN();
          continue;
        }
        estimate(estimator, packet ? &*packet : nullptr, x, y, e, &steps);
        for (std::size_t j = 0; j < planes.size(); ++j) {
          planes[j][0][i] = static_cast<float>(e.visibility[j]);
          planes[j][1][i] = static_cast<float>(e.stderr[j]);
          planes[j][2][i] = static_cast<float>(e.samples);
        }
      }
      progress.advance();
    }
    total += steps;
  });
  progress.finish();
  result.stats.rays = total.load();
  result.stats.seconds = watch.seconds();
  return result;
}

}  // namespace fxt
