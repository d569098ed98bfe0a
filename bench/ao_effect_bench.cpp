// AO shaders: each pass's time on lavapipe (device timestamps) at 1280x720 for both tiers and for
// taps 4..32, beside the float C++ twin of the same pass run multi-threaded (TBB over rows) on
// the same pixels, and their ratio (twin / lavapipe) per pass. Input: the cornell-box G-buffer.
#include <benchmark/benchmark.h>

#include <map>

#include "core/timer.h"
#include "effects/ao/ao_effect.h"
#include "effects/ao/ao_twin.h"
#include "effects/vulkan/glsl_compiler.h"
#include "effects/vulkan/vulkan_context.h"
#include "groundtruth/gbuffer.h"
#include "scenes/scene_library.h"

namespace fxt {
namespace {

constexpr int kWidth = 1280;
constexpr int kHeight = 720;

const AoEffectInputs& inputs() {
  static const AoEffectInputs in = [] {
    Scene scene = loadScene("cornell-box");
    scene.resolution = {kWidth, kHeight};
    EmbreeDevice device;
    RayScene rays(scene, device);
    const AoCamera camera =
        aoCamera(scene.worldTransform(scene.camera.node, scene.shutter.center),
                 scene.camera.fovYDegrees, scene.camera.nearPlane, scene.camera.farPlane);
    return aoEffectInputs(renderGBuffer(rays), camera);
  }();
  return in;
}

const vk::VulkanContext& context() {
  static const vk::VulkanContext c;
  return c;
}

// Per pass: lavapipe ns (timestamps) and twin ns (wall clock), summed over iterations.
void AoPasses(benchmark::State& state, AoEffectSettings settings) {
  const AoEffectInputs& in = inputs();
  const AoEffect effect(context(), vk::GlslCompiler(), settings);
  (void)effect.run(in);  // warm: first-use costs of the driver stay out of the numbers
  const AoEffectParams params = resolveAoEffect(settings, in.camera, kWidth, kHeight);
  const AoStoredInputs stored = storeAoInputs(in, settings);
  const AoEffectTwin<float> twin(params);
  std::map<std::string, double> gpuNs, twinNs;
  for (auto _ : state) {
    const AoEffectRun run = effect.run(in);
    double total = 0.0;
    for (const auto& t : run.passTimes) {
      gpuNs[t.pass] += t.nanoseconds;
      total += t.nanoseconds;
    }
    state.SetIterationTime(total * 1e-9);

    Stopwatch watch;
    const auto level0 = twin.cameraSpaceZPass(stored.depth);
    twinNs[CameraSpaceZPass::kName] += watch.seconds() * 1e9;
    watch.restart();
    const auto normals = twin.normalPass(convertAoGrid<glm::vec4>(stored.normals), level0);
    twinNs[NormalPass::kName] += watch.seconds() * 1e9;
    watch.restart();
    const auto atlas = twin.depthMipPass(level0);
    if (params.constants.mipLevels > 1) twinNs[DepthMipPass::kName] += watch.seconds() * 1e9;
    watch.restart();
    const auto gathered = twin.gatherPass(atlas, normals);
    twinNs[AoGatherPass::kName] += watch.seconds() * 1e9;
    watch.restart();
    const auto blurredX = twin.blurPass(gathered, BlurAxis::Horizontal);
    twinNs[BilateralBlurPass::kHorizontalName] += watch.seconds() * 1e9;
    watch.restart();
    const auto blurred = twin.blurPass(blurredX, BlurAxis::Vertical);
    twinNs[BilateralBlurPass::kVerticalName] += watch.seconds() * 1e9;
    benchmark::DoNotOptimize(blurred.texels.data());
  }
  const double n = static_cast<double>(state.iterations());
  double gpuTotal = 0.0, twinTotal = 0.0;
  for (const auto& [pass, ns] : gpuNs) {
    state.counters["lvp_" + pass + "_ms"] = ns / n * 1e-6;
    state.counters["twin_" + pass + "_ms"] = twinNs[pass] / n * 1e-6;
    state.counters["twin/lvp_" + pass] = twinNs[pass] / ns;
    gpuTotal += ns;
    twinTotal += twinNs[pass];
  }
  state.counters["lvp_total_ms"] = gpuTotal / n * 1e-6;
  state.counters["twin/lvp_total"] = twinTotal / gpuTotal;
}

void registerAll() {
  for (const auto* tier : {&kAoCurrentGen, &kAoDx11}) {
    for (int taps : {0, 4, 8, 16, 32}) {  // 0: the tier's own tap count
      if (taps == tier->taps) continue;
      AoEffectSettings s = *tier;
      if (taps > 0) s.taps = taps;
      const std::string name = fmt::format("AoPasses/{}/taps:{}{}", tier->name, s.taps, taps ? "" : "/tier");
      benchmark::RegisterBenchmark(name.c_str(), AoPasses, s)
          ->Unit(benchmark::kMillisecond)
          ->UseManualTime()
          ->MinTime(1.0);
    }
  }
}

const int registered = (registerAll(), 0);

}  // namespace
}  // namespace fxt
