// Motion-blur shaders: each pass's time on lavapipe (device timestamps) at 1280x720 for both
// tiers, beside the float C++ twin of the same pass run multi-threaded (TBB) over the same
// pixels, and their ratio (twin / lavapipe) per pass. Two inputs: the cornell-box G-buffer as it
// is (a small block moves; most pixels take the "still" branch), and the same G-buffer panning
// 12 px right and 3 px down everywhere, so that every pixel gathers.
#include <benchmark/benchmark.h>

#include <map>

#include "core/timer.h"
#include "effects/motionblur/motion_blur_effect.h"
#include "effects/motionblur/motion_blur_twin.h"
#include "effects/vulkan/glsl_compiler.h"
#include "effects/vulkan/vulkan_context.h"
#include "groundtruth/gbuffer.h"
#include "scenes/scene_library.h"

namespace fxt {
namespace {

constexpr int kWidth = 1280;
constexpr int kHeight = 720;

const MotionBlurInputs& inputs(bool panning) {
  static const MotionBlurInputs still = [] {
    Scene scene = loadScene("cornell-box");
    scene.resolution = {kWidth, kHeight};
    EmbreeDevice device;
    RayScene rays(scene, device);
    return motionBlurInputs(renderGBuffer(rays));
  }();
  static const MotionBlurInputs pan = [] {
    MotionBlurInputs in = still;
    for (auto& v : in.velocity.texels) v += glm::vec2(12.0f, 3.0f);
    return in;
  }();
  return panning ? pan : still;
}

const vk::VulkanContext& context() {
  static const vk::VulkanContext c;
  return c;
}

// Per pass: lavapipe ns (timestamps) and twin ns (wall clock), summed over iterations.
void MotionBlurPasses(benchmark::State& state, const MotionBlurSettings& tier, bool panning) {
  const MotionBlurInputs& in = inputs(panning);
  const MotionBlurEffect effect(context(), vk::GlslCompiler(), tier);
  (void)effect.run(in);  // warm: first-use costs of the driver stay out of the numbers
  const MotionBlurParams params = resolveMotionBlur(tier, kWidth, kHeight);
  const MotionBlurTwin<float> twin(params);
  const auto color = in.color;
  std::map<std::string, double> gpuNs, twinNs;
  for (auto _ : state) {
    const MotionBlurRun run = effect.run(in);
    double total = 0.0;
    for (const auto& t : run.passTimes) {
      gpuNs[t.pass] += t.nanoseconds;
      total += t.nanoseconds;
    }
    state.SetIterationTime(total * 1e-9);

    Stopwatch watch;
    const auto packed = twin.velocityPass(in.velocity, in.depth);
    twinNs[VelocityPass::kName] += watch.seconds() * 1e9;
    watch.restart();
    const auto tileMax = twin.tileMaxPass(packed);
    twinNs[TileMaxPass::kName] += watch.seconds() * 1e9;
    watch.restart();
    const auto neighborMax = twin.neighborMaxPass(tileMax);
    twinNs[NeighborMaxPass::kName] += watch.seconds() * 1e9;
    watch.restart();
    const auto output = twin.reconstructionPass(color, packed, neighborMax);
    twinNs[ReconstructionPass::kName] += watch.seconds() * 1e9;
    benchmark::DoNotOptimize(output.texels.data());
  }
  const double n = static_cast<double>(state.iterations());
  for (const auto& [pass, ns] : gpuNs) {
    state.counters["lvp_" + pass + "_ms"] = ns / n * 1e-6;
    state.counters["twin_" + pass + "_ms"] = twinNs[pass] / n * 1e-6;
    state.counters["twin/lvp_" + pass] = twinNs[pass] / ns;
  }
}

void registerAll() {
  for (const auto* tier : {&kMotionBlurCurrentGen, &kMotionBlurDx11}) {
    for (const bool panning : {false, true}) {
      const std::string name =
          "MotionBlurPasses/" + tier->name + (panning ? "/panning" : "/cornell-box");
      benchmark::RegisterBenchmark(name.c_str(), MotionBlurPasses, *tier, panning)
          ->Unit(benchmark::kMillisecond)
          ->UseManualTime()
          ->MinTime(2.0);
    }
  }
}

const int registered = (registerAll(), 0);

}  // namespace
}  // namespace fxt
