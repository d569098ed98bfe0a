#include "groundtruth/mb_integrator.h"

#include <fmt/format.h>
#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>

#include <atomic>

#include "core/progress.h"
#include "core/timer.h"

namespace fxt {

namespace {
constexpr int kTile = 16;
constexpr std::uint32_t kMotionBlurSalt = 0x6d622d31u;  // "mb-1": pixels' seeds differ from AO's
}  // namespace

MotionBlurIntegrator::MotionBlurIntegrator(const RayScene& rays, MbSettings settings)
    : rays_(rays), settings_(settings), normals_(rays) {
  settings_.validate();
  const Scene& scene = rays_.scene();
  FXT_CHECK_MSG(!settings_.exposure || *settings_.exposure == scene.shutter.exposure,
                "the RayScene's exposure {} is not the settings' {}: build it from withMbShutter()",
                scene.shutter.exposure, *settings_.exposure);
  const ShutterInterval& shutter = scene.shutter;
  if (!(shutter.exposure > 0.0) ||
      scene.nodeStaticWithin(scene.camera.node, shutter.open(), shutter.close())) {
    fixedCamera_.emplace(scene, shutter.center);
    footprint_.emplace(rays_);
  } else if (scene.nodeOnlyTranslatesWithin(scene.camera.node, shutter.open(), shutter.close())) {
    translatingCamera_.emplace(
        TranslatingCamera{PinholeCamera(scene, shutter.center), NodeOrigin(scene, scene.camera.node)});
  }
}

std::uint32_t MotionBlurIntegrator::pixelSeed(std::uint32_t seed, int x, int y) {
  return hashCombine(hashCombine(hash32(seed ^ kMotionBlurSalt), static_cast<std::uint32_t>(x)),
                     static_cast<std::uint32_t>(y));
}

Ray MotionBlurIntegrator::cameraRay(double px, double py, double frameTime) const {
  if (fixedCamera_) return fixedCamera_->ray(px, py);
  if (translatingCamera_) {
    return {translatingCamera_->origin.at(frameTime), translatingCamera_->center.ray(px, py).direction};
  }
  // Any other moving camera is evaluated exactly at each sample's time: about 100 ns a sample
  // (bench/README.md). Interpolating it would save that at the price of exactness, which is
  // what this integrator is for.
  return PinholeCamera(rays_.scene(), frameTime).ray(px, py);
}

vec3 MotionBlurIntegrator::radiance(double px, double py, double frameTime) const {
  return radiance(cameraRay(px, py, frameTime), frameTime);
}

vec3 MotionBlurIntegrator::radiance(const Ray& ray, double frameTime) const {
  const auto hit = rays_.intersect(ray.origin, ray.direction, frameTime);
  if (!hit) return rays_.scene().background;
  return shadeHit(rays_, normals_, *hit, ray.direction, frameTime);
}

std::optional<MbEstimate> MotionBlurIntegrator::stillPixel(double px, double py) const {
  if (!footprint_) return std::nullopt;
  const Scene& scene = rays_.scene();
  const double tc = scene.shutter.center;
  const Ray ray = fixedCamera_->ray(px, py);
  const auto hit = rays_.intersect(ray.origin, ray.direction, tc);
  if (footprint_->reaches(ray, hit ? static_cast<double>(hit->distance) : kInfinity)) return std::nullopt;
  MbEstimate e;
  e.color = dvec3(hit ? shadeHit(rays_, normals_, *hit, ray.direction, tc) : scene.background);
  e.samples = 1;
  return e;
}

MbEstimate MotionBlurIntegrator::estimate(double px, double py, std::uint32_t pixelSeed,
                                          std::uint64_t* rays) const {
  const Scene& scene = rays_.scene();
  const ShutterInterval& shutter = scene.shutter;
  const dvec3 direction = translatingCamera_ ? translatingCamera_->center.ray(px, py).direction : dvec3(0.0);
  std::uint64_t traced = 0;
  MbEstimate e = estimateShutterAverage(
      settings_, pixelSeed, [&](std::span<const double> fractions, std::span<dvec3> colors) {
        // Single rays, as the sharp frame traces them. Embree's 8-wide packets ran this
        // 1.15-1.4x faster, but their kernel breaks coplanar ties differently (hard-cases'
        // decal on its floor), and a pixel nothing crosses must be the sharp frame exactly.
        for (std::size_t i = 0; i < fractions.size(); ++i) {
          const double t = shutter.open() + shutter.exposure * fractions[i];
          // A translating camera keeps the pixel's direction: only the origin is per sample.
          colors[i] = dvec3(translatingCamera_
                                ? radiance({translatingCamera_->origin.at(t), direction}, t)
                                : radiance(px, py, t));
        }
        traced += fractions.size();
      });
  if (rays) *rays += traced;
  return e;
}

MbResult MotionBlurIntegrator::render() const {
  const Scene& scene = rays_.scene();
  const int width = scene.resolution.x;
  const int height = scene.resolution.y;
  Stopwatch watch;

  MbResult result;
  Image& image = result.image = Image(width, height);
  std::span<float> color[3], stderrChannel[3];
  for (int c = 0; c < 3; ++c) color[c] = image.addChannel(mbchannel::kColor[c]);
  const std::span<float> worst = image.addChannel(mbchannel::kStderr);
  for (int c = 0; c < 3; ++c) stderrChannel[c] = image.addChannel(mbchannel::kStderrChannel[c]);
  const std::span<float> samples = image.addChannel(mbchannel::kSamples);

  auto& meta = image.metadata();
  meta["scene"] = scene.name;
  meta["kind"] = "mb";
  meta["mb.source"] = "integrated over the shutter";
  meta["shutter.center"] = fmt::format("{}", scene.shutter.center);
  meta["shutter.exposure"] = fmt::format("{}", scene.shutter.exposure);
  meta["mb.sampler"] = toString(settings_.sampler);
  meta["mb.replicates"] = std::to_string(settings_.replicates);
  meta["mb.min_samples"] = std::to_string(settings_.minSamples);
  meta["mb.max_samples"] = std::to_string(settings_.maxSamples);
  meta["mb.target_stderr"] = fmt::format("{}", settings_.targetStderr);
  meta["mb.seed"] = std::to_string(settings_.seed);
  meta["mb.stderr.definition"] = "standard error of the shutter average; mb.stderr = max over R, G, B";
  meta["mb.still.definition"] =
      "no moving geometry can be seen through the pixel (static camera): its sharp color, exactly; "
      "mb.stderr 0, mb.samples 1";
  meta["resolution"] = fmt::format("{}x{}", width, height);
  meta["version.fxtruth"] = FXTRUTH_VERSION;
  meta["version.embree"] = EmbreeDevice::version();

  const int tilesX = (width + kTile - 1) / kTile;
  const int tilesY = (height + kTile - 1) / kTile;
  Progress progress(fmt::format("truth mb {}", scene.name),
                    static_cast<std::uint64_t>(tilesX) * static_cast<std::uint64_t>(tilesY));
  std::atomic<std::uint64_t> totalRays{0}, totalStill{0};
  tbb::parallel_for(
      tbb::blocked_range2d<int>(0, tilesY, 1, 0, tilesX, 1), [&](const tbb::blocked_range2d<int>& r) {
        std::uint64_t traced = 0, stillCount = 0;
        for (int ty = r.rows().begin(); ty < r.rows().end(); ++ty) {
          for (int tx = r.cols().begin(); tx < r.cols().end(); ++tx) {
            for (int y = ty * kTile; y < std::min(height, (ty + 1) * kTile); ++y) {
              for (int x = tx * kTile; x < std::min(width, (tx + 1) * kTile); ++x) {
                const std::size_t i = image.index(x, y);
                const std::optional<MbEstimate> still = stillPixel(x + 0.5, y + 0.5);
                traced += footprint_ ? 1 : 0;  // the center ray that decided it
                stillCount += still ? 1 : 0;
                const MbEstimate e =
                    still ? *still : estimate(x + 0.5, y + 0.5, pixelSeed(settings_.seed, x, y), &traced);
                for (int c = 0; c < 3; ++c) {
                  color[c][i] = static_cast<float>(e.color[c]);
                  stderrChannel[c][i] = static_cast<float>(e.stderr[c]);
                }
                worst[i] = static_cast<float>(e.maxStderr());
                samples[i] = static_cast<float>(e.samples);
              }
            }
            progress.advance();
          }
        }
        totalRays += traced;
        totalStill += stillCount;
      });
  progress.finish();
  result.stats.rays = totalRays.load();
  result.stats.stillPixels = totalStill.load();
  meta["mb.still_pixels"] = std::to_string(result.stats.stillPixels);
  result.stats.seconds = watch.seconds();
  return result;
}

}  // namespace fxt
