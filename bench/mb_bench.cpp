// Motion-blur ground-truth costs: bare rtcIntersect1 rays/s on the motion-blurred BVH (rays at
// random shutter times) against the same scene built static, the integrator's rays/s (camera,
// trace and shading per time sample; compare with GBuffer/<scene>), the per-sample camera, and
// the time to a per-pixel standard error of 0.005 at 640x360 with Owen-Sobol and random times
// (still pixels, which nothing moving can reach, take one ray: the "still" counter).
#include <benchmark/benchmark.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <numeric>

#include "core/sampling.h"
#include "groundtruth/mb_integrator.h"
#include "scenes/scene_library.h"

namespace fxt {
namespace {

constexpr int kWidth = 640;
constexpr int kHeight = 360;
constexpr double kPixels = double(kWidth) * kHeight;

enum class Build { MotionBlurred, Static };

struct Fixture {
  Scene scene;
  EmbreeDevice device;
  std::unique_ptr<RayScene> rays;
  Fixture(const std::string& name, Build build) : scene(loadScene(name)) {
    scene.resolution = {kWidth, kHeight};
    // Exposure 0: every instance gets its one exact transform at the shutter center, and the
    // top-level BVH is an ordinary one. Same geometry, same rays.
    if (build == Build::Static) scene.shutter.exposure = 0.0;
    rays = std::make_unique<RayScene>(scene, device);
  }
};

// rtcIntersect1 of one float ray at Embree time `time`, nearer than `tfar`; the distance or inf.
float trace(RTCScene scene, const Ray& r, float time, float tfar) {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh{};
  rh.ray.org_x = float(r.origin.x), rh.ray.org_y = float(r.origin.y), rh.ray.org_z = float(r.origin.z);
  rh.ray.dir_x = float(r.direction.x), rh.ray.dir_y = float(r.direction.y), rh.ray.dir_z = float(r.direction.z);
  rh.ray.tfar = tfar;
  rh.ray.time = time;
  rh.ray.mask = ~0u;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene, &ctx, &rh);
  return rh.hit.geomID != RTC_INVALID_GEOMETRY_ID ? rh.ray.tfar : kInfinity;
}

float randomTime(int x, int y) {
  return float(RandomSequence(static_cast<std::uint32_t>(y)).sample(static_cast<std::uint32_t>(x), 0));
}

// What a two-level split would cost: the static instances in one ordinary BVH, the moving
// ones in a motion-blurred BVH of their own, the second query bounded by the first's hit.
// (Not how RayScene is built today: the measured alternative to one motion-blurred BVH.)
void SplitBvhRays(benchmark::State& state, const std::string& name) {
  const Scene scene = [&] {
    Scene s = loadScene(name);
    s.resolution = {kWidth, kHeight};
    return s;
  }();
  Scene still = scene, moving = scene;
  still.instances.clear();
  moving.instances.clear();
  for (const auto& inst : scene.instances) {
    const bool moves = !scene.nodeStaticWithin(inst.node, scene.shutter.open(), scene.shutter.close());
    (moves ? moving : still).instances.push_back(inst);
  }
  EmbreeDevice device;
  const RayScene stillRays(still, device), movingRays(moving, device);
  const PinholeCamera camera(scene, scene.shutter.center);
  for (auto _ : state) {
    std::atomic<unsigned> hits{0};
    tbb::parallel_for(tbb::blocked_range<int>(0, kHeight), [&](const tbb::blocked_range<int>& rows) {
      unsigned local = 0;
      for (int y = rows.begin(); y < rows.end(); ++y) {
        for (int x = 0; x < kWidth; ++x) {
          const Ray r = camera.ray(x + 0.5, y + 0.5);
          const float time = randomTime(x, y);
          const float near = trace(stillRays.movingHandle(), r, time, kInfinity);
          const float nearest = trace(movingRays.movingHandle(), r, time, near);
          local += nearest < kInfinity;
        }
      }
      hits += local;
    });
    benchmark::DoNotOptimize(hits.load());
  }
  state.counters["rays/s"] = benchmark::Counter(kPixels, benchmark::Counter::kIsIterationInvariantRate);
}

// The sharp frame's camera rays, each at its own random shutter time (ignored when static).
void BvhRays(benchmark::State& state, const std::string& name, Build build) {
  Fixture f(name, build);
  const PinholeCamera camera(f.scene, f.scene.shutter.center);
  for (auto _ : state) {
    std::atomic<unsigned> hits{0};
    tbb::parallel_for(tbb::blocked_range<int>(0, kHeight), [&](const tbb::blocked_range<int>& rows) {
      unsigned local = 0;
      for (int y = rows.begin(); y < rows.end(); ++y) {
        for (int x = 0; x < kWidth; ++x) {
          local += trace(f.rays->movingHandle(), camera.ray(x + 0.5, y + 0.5), randomTime(x, y), kInfinity) < kInfinity;
        }
      }
      hits += local;
    });
    benchmark::DoNotOptimize(hits.load());
  }
  state.counters["rays/s"] = benchmark::Counter(kPixels, benchmark::Counter::kIsIterationInvariantRate);
}

// The integrator at a fixed 64 time samples per pixel (still pixels: one ray): rays/s with
// everything a sample costs.
void Integrator(benchmark::State& state, const std::string& name) {
  Fixture f(name, Build::MotionBlurred);
  MbSettings s;
  s.minSamples = s.maxSamples = 64;
  s.targetStderr = 0.0;
  const MotionBlurIntegrator mb(*f.rays, s);
  MbStats stats;
  for (auto _ : state) stats = mb.render().stats;
  state.counters["rays/s"] = benchmark::Counter(double(stats.rays), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["still"] = double(stats.stillPixels) / kPixels;
}

// A moving camera is evaluated at every sample's time: what that costs per sample.
void CameraPerSample(benchmark::State& state, const std::string& name) {
  const Scene scene = loadScene(name);
  std::uint32_t i = 0;
  for (auto _ : state) {
    const double t = scene.shutter.open() + scene.shutter.exposure * RandomSequence(1).sample(i++, 0);
    benchmark::DoNotOptimize(PinholeCamera(scene, t).ray(320.5, 180.5));
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

// Time to per-pixel stderr 0.005 (the default target) over the whole 640x360 image.
void TimeToStderr(benchmark::State& state, const std::string& name, AoSampler sampler) {
  Fixture f(name, Build::MotionBlurred);
  MbSettings s;
  s.sampler = sampler;
  s.maxSamples = 1 << 16;  // high enough that random times reach the target too
  const MotionBlurIntegrator mb(*f.rays, s);
  MbResult result;
  for (auto _ : state) result = mb.render();
  auto n = result.image.channel(mbchannel::kSamples);
  auto se = result.image.channel(mbchannel::kStderr);
  std::vector<float> sorted(n.begin(), n.end());
  std::sort(sorted.begin(), sorted.end());
  state.counters["mean_samples"] = std::accumulate(n.begin(), n.end(), 0.0) / kPixels;
  state.counters["p99_samples"] = sorted[static_cast<std::size_t>(0.99 * kPixels)];
  state.counters["max_samples"] = sorted.back();
  state.counters["at_target"] =
      double(std::count_if(se.begin(), se.end(), [&](float e) { return e <= s.targetStderr; })) / kPixels;
  state.counters["Mrays"] = double(result.stats.rays) * 1e-6;
  state.counters["rays/s"] = double(result.stats.rays) / result.stats.seconds;
  state.counters["still"] = double(result.stats.stillPixels) / kPixels;
}

void registerAll() {
  for (const char* name : {"cornell-box", "suzanne", "boombox", "hard-cases"}) {
    const std::string n = name;
    benchmark::RegisterBenchmark(("MbBvhRays/" + n + "/motion-blurred").c_str(), BvhRays, n, Build::MotionBlurred)
        ->Unit(benchmark::kMillisecond)->UseRealTime();
    benchmark::RegisterBenchmark(("MbBvhRays/" + n + "/static").c_str(), BvhRays, n, Build::Static)
        ->Unit(benchmark::kMillisecond)->UseRealTime();
    benchmark::RegisterBenchmark(("MbBvhRays/" + n + "/split-static-and-moving").c_str(), SplitBvhRays, n)
        ->Unit(benchmark::kMillisecond)->UseRealTime();
    benchmark::RegisterBenchmark(("MbIntegrator64/" + n).c_str(), Integrator, n)
        ->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);
  }
  benchmark::RegisterBenchmark("MbCameraPerSample/suzanne", CameraPerSample, std::string("suzanne"));
  for (AoSampler sampler : {AoSampler::OwenSobol, AoSampler::Random}) {
    benchmark::RegisterBenchmark((std::string("MbTimeToStderr0.005/cornell-box/") + toString(sampler)).c_str(),
                                 TimeToStderr, std::string("cornell-box"), sampler)
        ->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
  }
}

const int registered = (registerAll(), 0);

}  // namespace
}  // namespace fxt
