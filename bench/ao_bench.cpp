// AO ground truth: the integrator's rays/s against a bare loop of the same Embree occlusion
// queries over the same rays (the achievable limit here), single rays vs packets of 8, and
// the time to reach a per-pixel standard error of 0.005 with Owen-Sobol vs random sampling.
#include <benchmark/benchmark.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>

#include "groundtruth/ao_integrator.h"
#include "groundtruth/pinhole_camera.h"
#include "groundtruth/surface.h"
#include "scenes/scene_library.h"

namespace fxt {
namespace {

constexpr int kSamples = 64;
constexpr double kRadius = 0.25;

struct AoFixture {
  Scene scene;
  EmbreeDevice device;
  std::unique_ptr<RayScene> rays;
  AoSettings settings;
  // The exact rays the integrator traces, recorded once: origin xyz, direction xyz.
  std::vector<float> recorded;

  AoFixture() : scene(loadScene("suzanne")) {
    scene.resolution = {640, 360};
    rays = std::make_unique<RayScene>(scene, device);
    settings.radii = {kRadius};
    settings.minSamples = settings.maxSamples = kSamples;
    settings.targetStderr = 0.0;
    record();
  }

  void record() {
    const PinholeCamera camera(scene, scene.shutter.center);
    const double tc = scene.shutter.center;
    for (int y = 0; y < 360; ++y) {
      for (int x = 0; x < 640; ++x) {
        const Ray ray = camera.ray(x + 0.5, y + 0.5);
        const auto hit = rays->intersect(ray.origin, ray.direction, tc);
        if (!hit) continue;
        const SurfacePoint s = evaluateSurface(*rays, *hit, ray.origin, ray.direction, tc);
        const dvec3 o = s.position + s.normal * AmbientOcclusionIntegrator::rayOffset(s.position);
        (void)estimateAo(settings, AmbientOcclusionIntegrator::pixelSeed(settings.seed, x, y),
                         basisAround(s.normal),
                         [&](std::span<const dvec3> dirs, double, std::span<double> out) {
                           for (std::size_t k = 0; k < dirs.size(); ++k) {
                             const dvec3 d = dirs[k];
                             recorded.insert(recorded.end(), {float(o.x), float(o.y), float(o.z),
                                                              float(d.x), float(d.y), float(d.z)});
                             out[k] = kInfinity;
                           }
                         });
      }
    }
  }
  [[nodiscard]] std::size_t rayCount() const { return recorded.size() / 6; }
};

AoFixture& fixture() {
  static AoFixture f;
  return f;
}

void AoIntegratorRays(benchmark::State& state) {
  AoFixture& f = fixture();
  const AmbientOcclusionIntegrator ao(*f.rays, f.settings);
  std::uint64_t rays = 0;
  for (auto _ : state) rays += ao.render().stats.rays;
  state.counters["rays/s"] = benchmark::Counter(static_cast<double>(rays), benchmark::Counter::kIsRate);
}

void BareOccluded1(benchmark::State& state) {
  AoFixture& f = fixture();
  const float time = f.rays->embreeTime(f.scene.shutter.center);
  const auto n = f.rayCount();
  for (auto _ : state) {
    std::atomic<std::size_t> blocked{0};
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const auto& r) {
      std::size_t local = 0;
      for (std::size_t i = r.begin(); i < r.end(); ++i) {
        const float* p = &f.recorded[i * 6];
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        RTCRay ray{p[0], p[1], p[2], 0.0f, p[3], p[4], p[5], time, float(kRadius), ~0u, 0, 0};
        rtcOccluded1(f.rays->handle(), &ctx, &ray);
        local += ray.tfar < 0.0f;
      }
      blocked += local;
    });
    benchmark::DoNotOptimize(blocked.load());
    state.counters["blocked"] = static_cast<double>(blocked.load());
  }
  state.counters["rays/s"] = benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate);
}

void BareOccluded8(benchmark::State& state) {
  // Packets of 8 consecutive rays: 8 directions from the same pixel, the most coherent
  // grouping AO rays offer.
  AoFixture& f = fixture();
  const float time = f.rays->embreeTime(f.scene.shutter.center);
  const auto n = f.rayCount();
  for (auto _ : state) {
    std::atomic<std::size_t> blocked{0};
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n / 8, 512), [&](const auto& r) {
      std::size_t local = 0;
      for (std::size_t b = r.begin(); b < r.end(); ++b) {
        alignas(32) RTCRay8 packet;
        alignas(32) int valid[8];
        for (int k = 0; k < 8; ++k) {
          const float* p = &f.recorded[(b * 8 + static_cast<std::size_t>(k)) * 6];
          packet.org_x[k] = p[0], packet.org_y[k] = p[1], packet.org_z[k] = p[2];
          packet.dir_x[k] = p[3], packet.dir_y[k] = p[4], packet.dir_z[k] = p[5];
          packet.tnear[k] = 0.0f, packet.tfar[k] = float(kRadius), packet.time[k] = time;
          packet.mask[k] = ~0u, packet.id[k] = 0, packet.flags[k] = 0;
          valid[k] = -1;
        }
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        rtcOccluded8(valid, f.rays->handle(), &ctx, &packet);
        for (int k = 0; k < 8; ++k) local += packet.tfar[k] < 0.0f;
      }
      blocked += local;
    });
    benchmark::DoNotOptimize(blocked.load());
    state.counters["blocked"] = static_cast<double>(blocked.load());
  }
  state.counters["rays/s"] = benchmark::Counter(static_cast<double>(n / 8 * 8), benchmark::Counter::kIsIterationInvariantRate);
}

void AoToStderr(benchmark::State& state, AoSampler sampler) {
  AoFixture& f = fixture();
  AoSettings s;
  s.radii = {kRadius};
  s.sampler = sampler;
  s.targetStderr = 0.005;
  s.maxSamples = 1 << 16;
  const AmbientOcclusionIntegrator ao(*f.rays, s);
  AoResult result;
  for (auto _ : state) result = ao.render();
  auto se = result.images[0].channel(aochannel::kStderr);
  auto ns = result.images[0].channel(aochannel::kSamples);
  double worst = 0.0, samples = 0.0;
  int pixels = 0;
  for (std::size_t i = 0; i < se.size(); ++i) {
    if (ns[i] == 0.0f) continue;
    worst = std::max(worst, double(se[i]));
    samples += ns[i];
    ++pixels;
  }
  state.counters["rays"] = static_cast<double>(result.stats.rays);
  state.counters["mean_spp"] = samples / pixels;
  state.counters["max_stderr"] = worst;
}

BENCHMARK(AoIntegratorRays)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BareOccluded1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BareOccluded8)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(AoToStderr, owen_sobol, AoSampler::OwenSobol)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK_CAPTURE(AoToStderr, random, AoSampler::Random)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace
}  // namespace fxt
