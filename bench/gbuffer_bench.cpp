// G-buffer throughput (primary rays/s, including shading and velocity) on the built-in
// scenes, beside a bare rtcIntersect1 loop over the same camera rays: the achievable limit.
#include <benchmark/benchmark.h>
#include <spdlog/spdlog.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "groundtruth/gbuffer.h"
#include "groundtruth/pinhole_camera.h"
#include "scenes/scene_library.h"

namespace fxt {
namespace {

struct Fixture {
  Scene scene;
  EmbreeDevice device;
  std::unique_ptr<RayScene> rays;
  explicit Fixture(const std::string& name) : scene(loadScene(name)) {
    scene.resolution = {640, 360};
    rays = std::make_unique<RayScene>(scene, device);
  }
};

void GBuffer(benchmark::State& state, const std::string& name) {
  Fixture f(name);
  for (auto _ : state) benchmark::DoNotOptimize(renderGBuffer(*f.rays));
  state.counters["rays/s"] = benchmark::Counter(640.0 * 360.0, benchmark::Counter::kIsIterationInvariantRate);
}

void BareEmbree(benchmark::State& state, const std::string& name) {
  Fixture f(name);
  const PinholeCamera camera(f.scene, f.scene.shutter.center);
  const float time = f.rays->embreeTime(f.scene.shutter.center);
  for (auto _ : state) {
    std::atomic<unsigned> hits{0};
    tbb::parallel_for(tbb::blocked_range<int>(0, 360), [&](const tbb::blocked_range<int>& rows) {
      unsigned local = 0;
      for (int y = rows.begin(); y < rows.end(); ++y) {
        for (int x = 0; x < 640; ++x) {
          const Ray r = camera.ray(x + 0.5, y + 0.5);
          RTCIntersectContext ctx;
          rtcInitIntersectContext(&ctx);
          RTCRayHit rh{};
          rh.ray.org_x = float(r.origin.x), rh.ray.org_y = float(r.origin.y), rh.ray.org_z = float(r.origin.z);
          rh.ray.dir_x = float(r.direction.x), rh.ray.dir_y = float(r.direction.y), rh.ray.dir_z = float(r.direction.z);
          rh.ray.tfar = kInfinity;
          rh.ray.time = time;
          rh.ray.mask = ~0u;
          rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
          rtcIntersect1(f.rays->handle(f.scene.shutter.center), &ctx, &rh);
          local += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
        }
      }
      hits += local;
    });
    benchmark::DoNotOptimize(hits.load());
  }
  state.counters["rays/s"] = benchmark::Counter(640.0 * 360.0, benchmark::Counter::kIsIterationInvariantRate);
}

void registerAll() {
  for (const char* name : {"cornell-box", "suzanne", "boombox", "hard-cases"}) {
    benchmark::RegisterBenchmark((std::string("GBuffer/") + name).c_str(), GBuffer, name)
        ->Unit(benchmark::kMillisecond)->UseRealTime();
    benchmark::RegisterBenchmark((std::string("BareEmbreePrimary/") + name).c_str(), BareEmbree, name)
        ->Unit(benchmark::kMillisecond)->UseRealTime();
  }
}

const int registered = (registerAll(), 0);

}  // namespace
}  // namespace fxt
