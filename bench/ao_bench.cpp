// AO ground truth: the integrator's rays/s against bare loops of Embree occlusion queries over
// the same rays (single rays, packets of 8 and of 16: the achievable limit), measured in the
// same iteration so the machine's load cancels out of the ratio; the height-field reference
// against the truth; and the time to reach a per-pixel standard error of 0.005 with Owen-Sobol
// and random sampling.
#include <benchmark/benchmark.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <ctime>

#include "core/error.h"
#include "core/timer.h"
#include "groundtruth/ao_integrator.h"
#include "groundtruth/gbuffer.h"
#include "groundtruth/heightfield_ao.h"
#include "scenes/scene_library.h"

namespace fxt {
namespace {

constexpr double kRadius = 0.25;
// Every pixel's first round at the default settings: 32 directions for each of 16 replicates.
constexpr int kSamples = 512;

struct AoFixture {
  Scene scene;
  EmbreeDevice device;
  std::unique_ptr<RayScene> rays;
  AoSettings settings;
  Image gbuffer;  // the primary hits, shared with the integrator as in the pipeline
  // The exact rays the integrator traces, recorded once: one origin per surface pixel and its
  // kSamples directions, in the order the integrator traces them.
  std::vector<float> origins, directions;

  AoFixture() : scene(loadScene("suzanne")) {
    scene.resolution = {320, 180};
    rays = std::make_unique<RayScene>(scene, device);
    settings.radii = {kRadius};
    settings.minSamples = settings.maxSamples = kSamples;
    settings.targetStderr = 0.0;
    gbuffer = renderGBuffer(*rays);
    record();
  }

  void record() {
    AoEstimator estimator(settings);
    auto depth = gbuffer.channel(gbuffer::kDepth);
    for (int y = 0; y < scene.resolution.y; ++y) {
      for (int x = 0; x < scene.resolution.x; ++x) {
        const std::size_t i = gbuffer.index(x, y);
        if (!std::isfinite(depth[i])) continue;
        const dvec3 p(gbuffer.channel(gbuffer::kPosition[0])[i], gbuffer.channel(gbuffer::kPosition[1])[i],
                      gbuffer.channel(gbuffer::kPosition[2])[i]);
        const dvec3 n = glm::normalize(dvec3(gbuffer.channel(gbuffer::kNormal[0])[i],
                                             gbuffer.channel(gbuffer::kNormal[1])[i],
                                             gbuffer.channel(gbuffer::kNormal[2])[i]));
        const vec3 o(p + n * AmbientOcclusionIntegrator::rayOffset(p));
        origins.insert(origins.end(), {o.x, o.y, o.z});
        (void)estimator.estimate(AmbientOcclusionIntegrator::pixelSeed(settings.seed, x, y),
                                 glm::mat3(basisAround(n)), [&](const DirectionLanes& d, int count, float* out) {
                                   for (int k = 0; k < count; ++k) {
                                     directions.insert(directions.end(), {d.x[k], d.y[k], d.z[k]});
                                     out[k] = kInfinity;
                                   }
                                 });
      }
    }
  }
  [[nodiscard]] std::size_t points() const { return origins.size() / 3; }
  [[nodiscard]] std::size_t rayCount() const { return directions.size() / 3; }
};

AoFixture& fixture() {
  static AoFixture f;
  return f;
}

// A bare loop over the recorded rays, `Width` rays of one point to a query (1: rtcOccluded1).
// Returns the rays blocked (the same count whatever the width: the same rays). Against the scene
// the integrator queries (frozen at the shutter center), or `scene`.
template <int Width>
std::size_t bareOccluded(const AoFixture& f, RTCScene scene = nullptr) {
  if (!scene) scene = f.rays->handle(f.scene.shutter.center);
  const float time = f.rays->embreeTime(f.scene.shutter.center);
  std::atomic<std::size_t> blocked{0};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, f.points(), 16), [&](const auto& r) {
    std::size_t local = 0;
    for (std::size_t p = r.begin(); p < r.end(); ++p) {
      const float* o = &f.origins[p * 3];
      const float* dirs = &f.directions[p * 3 * kSamples];
      for (int first = 0; first < kSamples; first += Width) {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        if constexpr (Width == 1) {
          const float* d = dirs + 3 * first;
          RTCRay ray{o[0], o[1], o[2], 0.0f, d[0], d[1], d[2], time, float(kRadius), ~0u, 0, 0};
          rtcOccluded1(scene, &ctx, &ray);
          local += ray.tfar < 0.0f;
        } else {
          using Packet = std::conditional_t<Width == 8, RTCRay8, RTCRay16>;
          alignas(64) Packet packet;
          alignas(64) int valid[Width];
          for (int k = 0; k < Width; ++k) {
            const float* d = dirs + 3 * (first + k);
            packet.org_x[k] = o[0], packet.org_y[k] = o[1], packet.org_z[k] = o[2];
            packet.dir_x[k] = d[0], packet.dir_y[k] = d[1], packet.dir_z[k] = d[2];
            packet.tnear[k] = 0.0f, packet.tfar[k] = float(kRadius), packet.time[k] = time;
            packet.mask[k] = ~0u, packet.id[k] = 0, packet.flags[k] = 0;
            valid[k] = -1;
          }
          if constexpr (Width == 8) {
            rtcOccluded8(valid, scene, &ctx, &packet);
          } else {
            rtcOccluded16(valid, scene, &ctx, &packet);
          }
          for (int k = 0; k < Width; ++k) local += packet.tfar[k] < 0.0f;
        }
      }
    }
    blocked += local;
  });
  return blocked.load();
}

// One iteration runs the integrator (rendering from the G-buffer, as the pipeline does) and
// the bare loops back to back over the same rays; the ratio to the best bare loop is taken
// per iteration, so load from other work on the machine shifts both alike.
void AoRaysVsBare(benchmark::State& state) {
  AoFixture& f = fixture();
  const int width = static_cast<int>(state.range(0));
  const AmbientOcclusionIntegrator ao(*f.rays, f.settings, width);
  const double n = static_cast<double>(f.rayCount());
  double integrator = 0, bare1 = 0, bare8 = 0, bare16 = 0, ratio = 0;
  std::size_t blocked8 = 0, blocked16 = 0;
  // One untimed render first: the process's first one also starts TBB's workers and touches
  // its memory for the first time, costs the bare loops after it do not pay (it read 0.78-0.80
  // where the same integrator read 0.85-0.92 in the next benchmark, 2026-12-22).
  (void)ao.render(f.gbuffer);
  for (auto _ : state) {
    Stopwatch w;
    const AoResult result = ao.render(f.gbuffer);
    const double ti = w.seconds();
    FXT_CHECK_EQ(static_cast<double>(result.stats.rays), n);
    w.restart();
    blocked8 = bareOccluded<8>(f);
    const double t8 = w.seconds();
    w.restart();
    blocked16 = bareOccluded<16>(f);
    const double t16 = w.seconds();
    integrator += n / ti, bare8 += n / t8, bare16 += n / t16;
    ratio += (n / ti) / std::max(n / t8, n / t16);
  }
  if (state.range(1)) {  // single rays too (slow: once)
    Stopwatch w;
    FXT_CHECK_EQ(bareOccluded<1>(f), blocked16);
    bare1 = n / w.seconds();
  }
  FXT_CHECK_EQ(blocked8, blocked16);
  {
    // The same rays against the moving scene at the same time (what the integrator queried
    // before the frozen center scene): Embree's motion path, for the record.
    Stopwatch w;
    FXT_CHECK_EQ(bareOccluded<8>(f, f.rays->movingHandle()), blocked8);
    state.counters["bare8_moving_rays/s"] = n / w.seconds();
  }
  const double it = static_cast<double>(state.iterations());
  state.counters["integrator_rays/s"] = integrator / it;
  state.counters["bare8_rays/s"] = bare8 / it;
  state.counters["bare16_rays/s"] = bare16 / it;
  if (bare1 > 0) state.counters["bare1_rays/s"] = bare1;
  state.counters["integrator/best_bare"] = ratio / it;
  state.counters["rays"] = n;
  state.counters["packet_width"] = width == 0 ? (f.rays->native16() ? 16 : 8) : width;
}

// The height-field reference against the ray-traced truth it sits beside in every sweep, at
// the same settings (cornell-box's three radii, the pipeline's target), on the same G-buffer,
// in the same iteration: Embree against the occluder's boundary, and (`march`: slow, 10x) the
// half-pixel march it replaced.
void HeightFieldVsTruth(benchmark::State& state) {
  const bool march = state.range(0) != 0;
  Scene scene = loadScene("cornell-box");
  scene.resolution = {640, 360};
  EmbreeDevice device;
  const RayScene rays(scene, device);
  const Image gbuffer = renderGBuffer(rays);
  AoSettings s;
  s.radii = scene.effects.aoRadii;
  s.targetStderr = 0.01;
  // Wall time, and the process's CPU time (both threads): on a machine shared with other work
  // the wall time moves with the other work's load; the CPU time each part takes far less.
  // Three rounds, each part in turn, and the fastest of each: a slow spell of the machine
  // lands on one round, not on one part.
  constexpr int kRounds = 3;
  double truth = kInfinity, mesh = kInfinity, marched = 0, build = kInfinity;
  double truthCpu = kInfinity, meshCpu = kInfinity;
  auto cpu = [] { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; };
  std::uint64_t truthRays = 0, meshRays = 0;
  std::size_t quads = 0;
  for (auto _ : state) {
    for (int round = 0; round < kRounds; ++round) {
      Stopwatch w;
      double c = cpu();
      truthRays = AmbientOcclusionIntegrator(rays, s).render(gbuffer).stats.rays;
      truth = std::min(truth, w.seconds());
      truthCpu = std::min(truthCpu, cpu() - c);
      w.restart();
      c = cpu();
      meshRays = HeightFieldAo(gbuffer, scene, s).render().stats.rays;  // the mesh build included
      mesh = std::min(mesh, w.seconds());
      meshCpu = std::min(meshCpu, cpu() - c);
      w.restart();  // the build alone, for its share
      quads = HeightFieldMesh(gbuffer, PinholeCamera(scene, scene.shutter.center),
                              *std::max_element(s.radii.begin(), s.radii.end()))
                  .quads();
      build = std::min(build, w.seconds());
    }
    if (march) {
      Stopwatch w;
      (void)HeightFieldAo(gbuffer, scene, s, HeightFieldAo::Method::March).render();
      marched += w.seconds();
    }
  }
  const double it = static_cast<double>(state.iterations());
  state.counters["truth_s"] = truth;
  state.counters["heightfield_s"] = mesh;
  state.counters["heightfield/truth"] = mesh / truth;
  state.counters["heightfield/truth_cpu"] = meshCpu / truthCpu;
  state.counters["heightfield/truth_per_ray"] =
      (mesh / static_cast<double>(meshRays)) / (truth / static_cast<double>(truthRays));
  state.counters["mesh_build_s"] = build;
  state.counters["mesh_quads"] = static_cast<double>(quads);
  state.counters["truth_rays"] = static_cast<double>(truthRays);
  state.counters["heightfield_rays"] = static_cast<double>(meshRays);
  if (march) {
    state.counters["march_s"] = marched / it;
    state.counters["march/truth"] = marched / (truth * it);
  }
}

void AoToStderr(benchmark::State& state, AoSampler sampler) {
  Scene scene = loadScene("suzanne");
  scene.resolution = {640, 360};
  EmbreeDevice device;
  const RayScene rays(scene, device);
  const Image gbuffer = renderGBuffer(rays);
  AoSettings s;
  s.radii = {kRadius};
  s.sampler = sampler;
  s.targetStderr = 0.005;
  s.maxSamples = 1 << 16;
  const AmbientOcclusionIntegrator ao(rays, s);
  AoResult result;
  for (auto _ : state) result = ao.render(gbuffer);
  auto se = result.images[0].channel(aochannel::kStderr);
  auto ns = result.images[0].channel(aochannel::kSamples);
  std::vector<double> ses;
  double samples = 0.0;
  int atTarget = 0;
  for (std::size_t i = 0; i < se.size(); ++i) {
    if (ns[i] == 0.0f) continue;
    ses.push_back(se[i]);
    samples += ns[i];
    atTarget += se[i] <= s.targetStderr;
  }
  std::sort(ses.begin(), ses.end());
  const double pixels = static_cast<double>(ses.size());
  state.counters["rays"] = static_cast<double>(result.stats.rays);
  state.counters["rays/s"] = static_cast<double>(result.stats.rays) / result.stats.seconds;
  state.counters["mean_spp"] = samples / pixels;
  // Each half of the replicates stops at sqrt(2) of the target and is read where the other
  // stopped, so a few pixels end above it (stopping_rule.h): how many, and how far.
  state.counters["at_target"] = atTarget / pixels;
  state.counters["p99_stderr"] = ses[static_cast<std::size_t>(0.99 * (pixels - 1))];
  state.counters["max_stderr"] = ses.back();
}

// One batch of 16 directions on one thread: the integrator's own work per 16 rays, apart from
// Embree. (In the AVX2 clone a lane-uniform seed once cost 106 ns a batch of failed store
// forwards; core/sampling.cpp's splatLanes.)
void SampleBatch(benchmark::State& state) {
  SampleBits bits{};
  DirectionLanes directions{};
  const glm::mat3 basis(basisAround(glm::normalize(dvec3(0.3, 0.5, 0.8))));
  std::uint32_t batch = 0;
  for (auto _ : state) {
    if (state.range(0) == 0) {
      owenSobol2(0x9e3779b9u + (batch >> 5), (batch & 31u) * 16u, bits);
    } else {
      bits.u[0][0] = batch, bits.u[1][0] = batch * 0x85ebca6bu;
      hemisphereDirections(HemisphereMap::Cosine, bits, basis, directions);
    }
    benchmark::DoNotOptimize(bits);
    benchmark::DoNotOptimize(directions);
    ++batch;
  }
  state.SetItemsProcessed(state.iterations() * kSampleLanes);
}

// (packet width: 0 = native, 8, 16; single-ray loop too)
BENCHMARK(AoRaysVsBare)->Args({0, 1})->Args({8, 0})->Args({16, 0})->Unit(benchmark::kSecond)->UseRealTime()->Iterations(3);
BENCHMARK(SampleBatch)->ArgName("directions")->Arg(0)->Arg(1);
// Why a height-field ray costs more than a truth ray: the same single rays (cornell-box
// 640x360, every third pixel each way, 64 cosine-distributed directions to 1 m) through the
// height-field mesh and through the scene, split by whether the height field blocks them; one
// thread, the fastest of three rounds each, ns per ray.
void HeightFieldRayClasses(benchmark::State& state) {
  Scene scene = loadScene("cornell-box");
  scene.resolution = {640, 360};
  EmbreeDevice device;
  const RayScene rays(scene, device);
  const Image gbuffer = renderGBuffer(rays);
  const PinholeCamera camera(scene, scene.shutter.center);
  const HeightFieldMesh mesh(gbuffer, camera, 1.0);
  const auto depth = gbuffer.channel(gbuffer::kDepth);
  std::span<const float> pos[3], nor[3];
  for (int c = 0; c < 3; ++c) { pos[c] = gbuffer.channel(gbuffer::kPosition[c]); nor[c] = gbuffer.channel(gbuffer::kNormal[c]); }
  struct R { vec3 o, d; };
  std::vector<R> all;
  std::uint32_t rng = 12345;
  auto next = [&] { rng = rng * 1664525u + 1013904223u; return (rng >> 8) * (1.0 / 16777216.0); };
  for (int y = 1; y < 360; y += 3) for (int x = 1; x < 640; x += 3) {
    const std::size_t k = static_cast<std::size_t>(y) * 640 + static_cast<std::size_t>(x);
    if (!std::isfinite(depth[k])) continue;
    const dvec3 q(pos[0][k], pos[1][k], pos[2][k]), n = glm::normalize(dvec3(nor[0][k], nor[1][k], nor[2][k]));
    const dvec3 o = q + n * AmbientOcclusionIntegrator::rayOffset(q);
    const glm::dmat3 b = basisAround(n);
    for (int i = 0; i < 64; ++i) {
      const double u1 = next(), u2 = next(), r = std::sqrt(u1), phi = 2 * kPi * u2;
      const dvec3 d = b * dvec3(r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(0.0, 1 - u1)));
      all.push_back({vec3(o), vec3(glm::normalize(d))});
    }
  }
  auto trace = [&](RTCScene s, const std::vector<R>& rs, std::vector<float>* out) {
    RTCIntersectContext ctx; rtcInitIntersectContext(&ctx);
    Stopwatch w;
    for (const R& r : rs) {
      RTCRayHit h{};
      h.ray.org_x = r.o.x, h.ray.org_y = r.o.y, h.ray.org_z = r.o.z;
      h.ray.dir_x = r.d.x, h.ray.dir_y = r.d.y, h.ray.dir_z = r.d.z;
      h.ray.tnear = 0, h.ray.tfar = 1.0f, h.ray.mask = ~0u, h.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rtcIntersect1(s, &ctx, &h);
      if (out) out->push_back(h.hit.geomID == RTC_INVALID_GEOMETRY_ID ? kInfinity : h.ray.tfar);
    }
    return w.seconds();
  };
  std::vector<float> hf, tr;
  for (auto _ : state) {
    hf.clear(); tr.clear();
    trace(mesh.handle(), all, &hf);
    trace(rays.handle(scene.shutter.center), all, &tr);
    std::vector<R> hfHit, hfMiss, bothMiss;
    for (std::size_t i = 0; i < all.size(); ++i) {
      (hf[i] < kInfinity ? hfHit : hfMiss).push_back(all[i]);
      if (hf[i] == kInfinity && tr[i] == kInfinity) bothMiss.push_back(all[i]);
    }
    double best[8];  // all, then the height field's hits, its misses, and what both miss: mesh, scene
    for (double& b : best) b = kInfinity;
    for (int round = 0; round < 3; ++round) {
      best[0] = std::min(best[0], trace(mesh.handle(), all, nullptr));
      best[1] = std::min(best[1], trace(rays.handle(scene.shutter.center), all, nullptr));
      best[2] = std::min(best[2], trace(mesh.handle(), hfHit, nullptr));
      best[3] = std::min(best[3], trace(rays.handle(scene.shutter.center), hfHit, nullptr));
      best[4] = std::min(best[4], trace(mesh.handle(), hfMiss, nullptr));
      best[5] = std::min(best[5], trace(rays.handle(scene.shutter.center), hfMiss, nullptr));
      best[6] = std::min(best[6], trace(mesh.handle(), bothMiss, nullptr));
      best[7] = std::min(best[7], trace(rays.handle(scene.shutter.center), bothMiss, nullptr));
    }
    auto ns = [&](double s, std::size_t n) { return 1e9 * s / static_cast<double>(n); };
    state.counters["rays"] = static_cast<double>(all.size());
    state.counters["hf_hit_frac"] = static_cast<double>(hfHit.size()) / static_cast<double>(all.size());
    state.counters["all_hf_ns"] = ns(best[0], all.size());
    state.counters["all_truth_ns"] = ns(best[1], all.size());
    state.counters["hfhit_hf_ns"] = ns(best[2], hfHit.size());
    state.counters["hfhit_truth_ns"] = ns(best[3], hfHit.size());
    state.counters["hfmiss_hf_ns"] = ns(best[4], hfMiss.size());
    state.counters["hfmiss_truth_ns"] = ns(best[5], hfMiss.size());
    state.counters["bothmiss_hf_ns"] = ns(best[6], bothMiss.size());
    state.counters["bothmiss_truth_ns"] = ns(best[7], bothMiss.size());
    std::size_t trHit = 0; for (float t : tr) trHit += t < kInfinity;
    state.counters["truth_hit_frac"] = static_cast<double>(trHit) / static_cast<double>(all.size());
  }
}
BENCHMARK(HeightFieldRayClasses)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

BENCHMARK(HeightFieldVsTruth)->Arg(0)->Arg(1)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK_CAPTURE(AoToStderr, owen_sobol, AoSampler::OwenSobol)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK_CAPTURE(AoToStderr, random, AoSampler::Random)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace
}  // namespace fxt
