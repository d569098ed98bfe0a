// `fxtruth shade ao SCENE --tier current-gen|dx11 [knobs]`: the scene's G-buffer through the
// screen-space AO shaders on Vulkan; writes the visibility EXR (ao.V, ao.mask) and prints each
// pass's device time.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <optional>
#include <span>

#include "app/knob_options.h"
#include "app/pass_times.h"
#include "app/resolution_option.h"
#include "app/verbs.h"
#include "core/error.h"
#include "core/file_name.h"
#include "core/image_io.h"
#include "effects/ao/ao_effect.h"
#include "effects/ao/ao_knob_table.h"
#include "effects/vulkan/glsl_compiler.h"
#include "effects/vulkan/vulkan_context.h"
#include "groundtruth/gbuffer.h"
#include "scenes/scene_library.h"

namespace fxt::app {

namespace {

struct ShadeAoArgs {
  std::string scene;
  std::string tier = "current-gen";
  std::shared_ptr<GivenKnobs> knobs = std::make_shared<GivenKnobs>();  // unset ones keep the tier's
  std::vector<int> resolution;
  std::string output = "out";
  int runs = 3;
};

AoEffectSettings aoSettingsFrom(const ShadeAoArgs& a) {
  AoEffectSettings s = settingsFromKnobs(aoKnobTable(), aoTier(a.tier), a.tier, *a.knobs);
  validate(s);
  return s;
}

// The scene's G-buffer at the requested size, with the camera the AO reconstructs positions by.
AoEffectInputs inputsOf(const ShadeAoArgs& a, const GlobalOptions& global, std::string& name) {
  if (std::filesystem::path(a.scene).extension() == ".exr") {
    // A G-buffer file holds world-space normals but not the camera's orientation, which the AO
    // needs to bring them into camera space.
    throw makeError("{}: shade ao renders the G-buffer from a scene (built-in name, manifest or "
                    "glTF): a G-buffer file does not record the camera's orientation",
                    a.scene);
  }
  Scene scene = loadScene(a.scene, sceneLoadOptions(global));
  if (const auto r = resolutionFrom(a.resolution)) scene.resolution = *r;
  name = scene.name;
  if (!scene.effects.ambientOcclusion) {
    spdlog::info("scene '{}' does not ask for AO; shading it because you asked", scene.name);
  }
  EmbreeDevice device;
  RayScene rays(scene, device);
  const AoCamera camera =
      aoCamera(scene.worldTransform(scene.camera.node, scene.shutter.center),
               scene.camera.fovYDegrees, scene.camera.nearPlane, scene.camera.farPlane);
  return aoEffectInputs(renderGBuffer(rays), camera);
}

int runShadeAo(const ShadeAoArgs& a, const GlobalOptions& global) {
  const AoEffectSettings settings = aoSettingsFrom(a);
  std::string name;
  const AoEffectInputs inputs = inputsOf(a, global, name);

  vk::VulkanOptions options;
  options.device = global.device;
  const vk::VulkanContext context(options);
  const vk::GlslCompiler compiler(global.shaders.empty() ? vk::builtinShaderDir()
                                                         : std::filesystem::path(global.shaders));
  const AoEffect effect(context, compiler, settings);
  // Run 1 warms up (drivers may compile a pipeline on its first dispatch); the times are the
  // per-pass medians of the rest. Every run gives the same bits.
  std::vector<AoEffectRun> runs;
  for (int i = 0; i < a.runs; ++i) runs.push_back(effect.run(inputs));
  const auto times = medianPassTimes<AoEffectRun>(runs.size() > 1 ? std::span(runs).subspan(1) : std::span(runs));
  AoEffectRun run = std::move(runs.back());
  run.passTimes = times;
  if (!run.health.clean()) spdlog::warn("{}: {}", name, run.health.describe());

  const auto path = std::filesystem::path(a.output) / fmt::format("{}.ao.{}.exr", safeFileStem(name),
                                                           safeFileStem(a.knobs->empty() ? a.tier : a.tier + "-custom"));
  Image result = aoEffectImage(effect, run);
  result.metadata()["scene"] = name;
  writeExr(result, path);

  double sum = 0.0;
  std::size_t surface = 0;
  for (std::size_t i = 0; i < run.visibility.texels.size(); ++i) {
    if (run.mask.texels[i] == 0.0f) continue;
    sum += run.visibility.texels[i];
    ++surface;
  }
  if (global.quiet) return 0;
  fmt::print("{} {}x{}, ao {}\n  spiral turns {:g}, mip levels {}; mean V {:.4f} over {} surface pixels\n"
             "  on {}\n  device time per pass, {}:\n",
             name, inputs.width(), inputs.height(), describe(settings), run.params.kernel.spiralTurns,
             run.params.constants.mipLevels, surface ? sum / static_cast<double>(surface) : 1.0,
             surface, context.info().describe(),
             a.runs > 1 ? fmt::format("median of {} runs after a warm-up", a.runs - 1)
                        : std::string("one cold run"));
  printPassTimes(run.passTimes, path);
  return 0;
}

}  // namespace

void addShadeAoCommand(CLI::App& shade, VerbRun& run, const GlobalOptions& global) {
  auto a = std::make_shared<ShadeAoArgs>();
  auto* ao = shade.add_subcommand(
      "ao",
      "Ambient occlusion (camera-space z, normals, depth mips, spiral gather, bilateral blur): "
      "writes DIR/SCENE.ao.TIER.exr (ao.V, ao.mask) and prints each pass's device time");
  ao->add_option("scene", a->scene, "Built-in scene, manifest or glTF")->required();
  ao->add_option("--tier", a->tier, "Preset of every knob (the seed's table)")
      ->check(CLI::IsMember(aoTierNames()))
      ->capture_default_str();
  addKnobOptions(ao, aoKnobTable(), a->knobs);
  ao->add_option("--resolution", a->resolution, "Override the scene's WIDTH HEIGHT")->expected(2);
  ao->add_option("-o,--output", a->output, "Output folder")->capture_default_str();
  ao->add_option("--runs", a->runs, "Runs (the same bits each); times: medians after the first")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  ao->callback([&run, &global, a] { run = [&global, a] { return runShadeAo(*a, global); }; });
}

}  // namespace fxt::app
