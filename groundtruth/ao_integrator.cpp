#include "groundtruth/ao_integrator.h"

#include <fmt/format.h>
#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>

#include <atomic>

#include "core/error.h"
#include "core/progress.h"
#include "core/timer.h"
#include "groundtruth/gbuffer.h"

namespace fxt {

namespace {
constexpr int kTile = 16;

RayPacket::Query queryFor(bool occlusionOnly) {
  return occlusionOnly ? RayPacket::Query::Occluded : RayPacket::Query::Distance;
}
}  // namespace

AmbientOcclusionIntegrator::AmbientOcclusionIntegrator(const RayScene& rays, AoSettings settings,
                                                       int packetWidth)
    : rays_(rays), settings_(std::move(settings)), packetWidth_(packetWidth) {
  settings_.validate();
  occlusionOnly_ = settings_.radii.size() == 1 && settings_.weighting != AoWeighting::Obscurance;
}

double AmbientOcclusionIntegrator::rayOffset(const dvec3& p) {
  // 16 float ulps of the largest coordinate, and a floor for points near the origin.
  const double magnitude = std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  return 1e-5 + magnitude * 0x1p-19;
}

std::uint32_t AmbientOcclusionIntegrator::pixelSeed(std::uint32_t seed, int x, int y) {
  return hashCombine(hashCombine(hash32(seed), static_cast<std::uint32_t>(x)),
                     static_cast<std::uint32_t>(y));
}

AoEstimate AmbientOcclusionIntegrator::estimate(const dvec3& position, const dvec3& normal,
                                                std::uint32_t pointSeed, std::uint64_t* rays) const {
  AoEstimator estimator(settings_);
  RayPacket packet(rays_, rays_.scene().shutter.center, queryFor(occlusionOnly_), packetWidth_);
  packet.setOrigin(vec3(position + normal * rayOffset(position)), rays_.embreeTime(rays_.scene().shutter.center),
                   estimator.maxDistance());
  std::uint64_t traced = 0;
  AoEstimate e = estimator.estimate(pointSeed, glm::mat3(basisAround(normal)),
                                    [&](const DirectionLanes& directions, int count, float* distances) {
                                      packet.trace(directions, count, distances);
                                      traced += static_cast<std::uint64_t>(count);
                                    });
  if (rays) *rays += traced;
  return e;
}

AoResult AmbientOcclusionIntegrator::render() const { return render(renderGBuffer(rays_)); }

AoResult AmbientOcclusionIntegrator::render(const Image& gbuffer) const {
  const Scene& scene = rays_.scene();
  const int width = scene.resolution.x;
  const int height = scene.resolution.y;
  FXT_CHECK_EQ(gbuffer.width(), width);
  FXT_CHECK_EQ(gbuffer.height(), height);
  const float time = rays_.embreeTime(scene.shutter.center);
  const std::span<const float> depth = gbuffer.channel(gbuffer::kDepth);
  std::span<const float> position[3], normal[3];
  for (int c = 0; c < 3; ++c) {
    position[c] = gbuffer.channel(gbuffer::kPosition[c]);
    normal[c] = gbuffer.channel(gbuffer::kNormal[c]);
  }
  Stopwatch watch;

  AoResult result;
  struct Planes {
    std::span<float> v, se, n;
  };
  std::vector<Planes> planes;
  for (double r : settings_.radii) {
    Image& image = result.images.emplace_back(width, height);
    planes.push_back({image.addChannel(aochannel::kVisibility), image.addChannel(aochannel::kStderr),
                      image.addChannel(aochannel::kSamples)});
    auto& meta = image.metadata();
    meta["scene"] = scene.name;
    meta["kind"] = "ao";
    meta["ao.radius"] = fmt::format("{}", r);
    meta["ao.weighting"] = toString(settings_.weighting);
    meta["ao.sampler"] = toString(settings_.sampler);
    meta["ao.replicates"] = std::to_string(settings_.replicates);
    meta["ao.min_samples"] = std::to_string(settings_.minSamples);
    meta["ao.max_samples"] = std::to_string(settings_.maxSamples);
    meta["ao.target_stderr"] = fmt::format("{}", settings_.targetStderr);
    meta["ao.stderr.floor"] = "sqrt(replicates) / (2 samples): half a replicate's resolution step";
    meta["ao.seed"] = std::to_string(settings_.seed);
    meta["ao.sky"] = "NaN with ao.samples = 0 (no surface, no value)";
    meta["resolution"] = fmt::format("{}x{}", width, height);
    meta["version.fxtruth"] = FXTRUTH_VERSION;
    meta["version.embree"] = EmbreeDevice::version();
  }

  const int tilesX = (width + kTile - 1) / kTile;
  const int tilesY = (height + kTile - 1) / kTile;
  Progress progress(fmt::format("truth ao {}", scene.name),
                    static_cast<std::uint64_t>(tilesX) * static_cast<std::uint64_t>(tilesY));
  std::atomic<std::uint64_t> totalRays{0};
  tbb::parallel_for(
      tbb::blocked_range2d<int>(0, tilesY, 1, 0, tilesX, 1), [&](const tbb::blocked_range2d<int>& r) {
        // Per task: the estimator's scratch and one packet, reused for every pixel.
        AoEstimator estimator(settings_);
        RayPacket packet(rays_, rays_.scene().shutter.center, queryFor(occlusionOnly_), packetWidth_);
        AoEstimate e;
        std::uint64_t traced = 0;
        auto trace = [&](const DirectionLanes& directions, int count, float* distances) {
          packet.trace(directions, count, distances);
          traced += static_cast<std::uint64_t>(count);
        };
        for (int ty = r.rows().begin(); ty < r.rows().end(); ++ty) {
          for (int tx = r.cols().begin(); tx < r.cols().end(); ++tx) {
            for (int y = ty * kTile; y < std::min(height, (ty + 1) * kTile); ++y) {
              for (int x = tx * kTile; x < std::min(width, (tx + 1) * kTile); ++x) {
                const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                                      static_cast<std::size_t>(x);
                if (!std::isfinite(depth[i])) {
                  for (auto& p : planes) p.v[i] = p.se[i] = std::numeric_limits<float>::quiet_NaN();
                  continue;
                }
                // The G-buffer's float position is within half an ulp of the double hit
                // point; the offset (16 ulps) clears it as it clears Embree's float origin.
                const dvec3 p(position[0][i], position[1][i], position[2][i]);
                const dvec3 n = glm::normalize(dvec3(normal[0][i], normal[1][i], normal[2][i]));
                packet.setOrigin(vec3(p + n * rayOffset(p)), time, estimator.maxDistance());
                estimator.estimate(pixelSeed(settings_.seed, x, y), glm::mat3(basisAround(n)), trace, e);
                for (std::size_t j = 0; j < planes.size(); ++j) {
                  planes[j].v[i] = static_cast<float>(e.visibility[j]);
                  planes[j].se[i] = static_cast<float>(e.stderr[j]);
                  planes[j].n[i] = static_cast<float>(e.samples);
                }
              }
            }
            progress.advance();
          }
        }
        totalRays += traced;
      });
  progress.finish();
  result.stats.rays = totalRays.load();
  result.stats.seconds = watch.seconds();
  return result;
}

}  // namespace fxt
