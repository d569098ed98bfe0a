#include "groundtruth/heightfield_ao.h"

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>

#include "core/error.h"
#include "core/progress.h"
#include "core/timer.h"
#include "groundtruth/gbuffer.h"

namespace fxt {

HeightFieldAo::HeightFieldAo(const Image& gbuffer, const Scene& scene, AoSettings settings)
    : gbuffer_(gbuffer),
      scene_(scene),
      settings_(std::move(settings)),
      camera_(scene, scene.shutter.center),
      width_(gbuffer.width()),
      height_(gbuffer.height()) {
  settings_.validate();
  FXT_CHECK_EQ(width_, scene.resolution.x);
  FXT_CHECK_EQ(height_, scene.resolution.y);
  depth_ = gbuffer.channel(gbuffer::kDepth);
  for (int c = 0; c < 3; ++c) {
    position_[c] = gbuffer.channel(gbuffer::kPosition[c]);
    normal_[c] = gbuffer.channel(gbuffer::kNormal[c]);
  }
}

double HeightFieldAo::hitDistance(const dvec3& origin, const dvec3& direction, double rmax,
                                  int startPixel, std::uint64_t& steps) const {
  // Enough steps that consecutive points project at most half a pixel apart.
  const dvec2 a = camera_.project(origin);
  const dvec2 b = camera_.project(origin + direction * rmax);
  const double pixels = glm::length(b - a);
  const int count = static_cast<int>(std::clamp(std::ceil(2.0 * pixels), 4.0, 16384.0));
  // Camera-space position is linear along the ray: two vectors, no matrix per step.
  const dvec3 c0 = camera_.toCameraSpace(origin);
  const dvec3 cd = camera_.directionToCameraSpace(direction);
  for (int i = 1; i <= count; ++i) {
    ++steps;
    const double s = rmax * i / count;
    const dvec3 c = c0 + cd * s;
    if (c.z >= 0.0) return kInfinity;  // left through the camera plane
    const dvec2 px = camera_.cameraSpaceToPixels(c);
    if (px.x < 0.0 || px.y < 0.0 || px.x >= width_ || px.y >= height_) return kInfinity;
    const int index = static_cast<int>(px.y) * width_ + static_cast<int>(px.x);
    if (index == startPixel) continue;
    const auto k = static_cast<std::size_t>(index);
    if (!std::isfinite(depth_[k])) continue;  // sky: nothing there
    const dvec3 p = origin + direction * s;
    const dvec3 q(position_[0][k], position_[1][k], position_[2][k]);
    const dvec3 n(normal_[0][k], normal_[1][k], normal_[2][k]);
    if (glm::dot(n, p - q) < -AmbientOcclusionIntegrator::rayOffset(q)) return s;
  }
  return kInfinity;
}

AoEstimate HeightFieldAo::estimate(int x, int y, std::uint64_t* steps) const {
  AoEstimator estimator(settings_);
  AoEstimate e;
  estimate(estimator, x, y, e, steps);
  return e;
}

void HeightFieldAo::estimate(AoEstimator& estimator, int x, int y, AoEstimate& e, std::uint64_t* steps) const {
  const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                        static_cast<std::size_t>(x);
  FXT_CHECK(std::isfinite(depth_[i]));
  const dvec3 p(position_[0][i], position_[1][i], position_[2][i]);
  const dvec3 n = glm::normalize(dvec3(normal_[0][i], normal_[1][i], normal_[2][i]));
  const dvec3 origin = p + n * AmbientOcclusionIntegrator::rayOffset(p);
  const double rmax = estimator.maxDistance();
  std::uint64_t local = 0;
  estimator.estimate(AmbientOcclusionIntegrator::pixelSeed(settings_.seed, x, y), glm::mat3(basisAround(n)),
                     [&](const DirectionLanes& d, int count, float* out) {
                       for (int k = 0; k < count; ++k) {
                         out[k] = static_cast<float>(
                             hitDistance(origin, dvec3(d.x[k], d.y[k], d.z[k]), rmax, static_cast<int>(i), local));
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
    meta["version.fxtruth"] = FXTRUTH_VERSION;
  }
  Progress progress(fmt::format("height-field ao {}", scene_.name), static_cast<std::uint64_t>(height_));
  std::atomic<std::uint64_t> total{0};
  tbb::parallel_for(tbb::blocked_range<int>(0, height_), [&](const tbb::blocked_range<int>& rows) {
    std::uint64_t steps = 0;
    AoEstimator estimator(settings_);
    AoEstimate e;
    for (int y = rows.begin(); y < rows.end(); ++y) {
      for (int x = 0; x < width_; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                              static_cast<std::size_t>(x);
        if (!std::isfinite(depth_[i])) {
          for (auto& p : planes) p[0][i] = p[1][i] = std::numeric_limits<float>::quiet_NaN();
          continue;
        }
        estimate(estimator, x, y, e, &steps);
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
