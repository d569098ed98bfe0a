// `fxtruth shade mb SCENE --tier current-gen|dx11 [knobs]`: the scene's G-buffer (rendered, or
// read from a *.exr), through the motion-blur shaders on Vulkan; writes the result EXR and
// prints each pass's device time.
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
#include "effects/motionblur/motion_blur_effect.h"
#include "effects/motionblur/motion_blur_knob_table.h"
#include "effects/vulkan/glsl_compiler.h"
#include "effects/vulkan/vulkan_context.h"
#include "groundtruth/gbuffer.h"
#include "scenes/scene_library.h"

namespace fxt::app {

namespace {

struct ShadeMbArgs {
  std::string scene;
  std::string tier = "current-gen";
  std::shared_ptr<GivenKnobs> knobs = std::make_shared<GivenKnobs>();  // unset ones keep the tier's
  std::vector<int> resolution;
  std::string output = "out";
  int runs = 3;
};

MotionBlurSettings motionBlurSettingsFrom(const ShadeMbArgs& a) {
  MotionBlurSettings s = settingsFromKnobs(motionBlurKnobTable(), motionBlurTier(a.tier), a.tier, *a.knobs);
  validate(s);
  return s;
}

// A *.exr is read as a G-buffer; anything else is a scene to render.
Image gbufferOf(const ShadeMbArgs& a, const GlobalOptions& global, std::string& name) {
  if (std::filesystem::path(a.scene).extension() == ".exr") {
    if (!a.resolution.empty()) {
      throw makeError("--resolution: not with a G-buffer file ({})", a.scene);
    }
    name = std::filesystem::path(a.scene).stem().stem().string();
    return readExr(a.scene);
  }
  Scene scene = loadScene(a.scene, sceneLoadOptions(global));
  if (const auto r = resolutionFrom(a.resolution)) scene.resolution = *r;
  name = scene.name;
  EmbreeDevice device;
  RayScene rays(scene, device);
  return renderGBuffer(rays);
}

int runShadeMb(const ShadeMbArgs& a, const GlobalOptions& global) {
  const MotionBlurSettings settings = motionBlurSettingsFrom(a);
  std::string name;
  const Image gbuffer = gbufferOf(a, global, name);
  const MotionBlurInputs inputs = motionBlurInputs(gbuffer);

  vk::VulkanOptions options;
  options.device = global.device;
  const vk::VulkanContext context(options);
  const vk::GlslCompiler compiler(global.shaders.empty() ? vk::builtinShaderDir()
                                                         : std::filesystem::path(global.shaders));
  const MotionBlurEffect effect(context, compiler, settings);
  // Run 1 warms up (drivers may compile a pipeline on its first dispatch, and the G-buffer's
  // worker threads may still be spinning); the times are the per-pass medians of the rest.
  std::vector<MotionBlurRun> runs;
  for (int i = 0; i < a.runs; ++i) runs.push_back(effect.run(inputs));
  const auto times =
      medianPassTimes<MotionBlurRun>(runs.size() > 1 ? std::span(runs).subspan(1) : std::span(runs));
  MotionBlurRun run = std::move(runs.back());
  run.passTimes = times;
  if (!run.health.clean()) spdlog::warn("{}: {}", name, run.health.describe());

  const auto path =
      std::filesystem::path(a.output) / fmt::format("{}.mb.{}.exr", safeFileStem(name),
                                                           safeFileStem(a.knobs->empty() ? a.tier : a.tier + "-custom"));
  Image result = motionBlurImage(effect, run);
  result.metadata()["scene"] = name;
  writeExr(result, path);

  if (global.quiet) return 0;
  fmt::print("{} {}x{}, motion blur {}\n  on {}\n  device time per pass, {}:\n", name,
             inputs.width(), inputs.height(), describe(settings), context.info().describe(),
             a.runs > 1 ? fmt::format("median of {} runs after a warm-up", a.runs - 1)
                        : std::string("one cold run"));
  printPassTimes(run.passTimes, path);
  return 0;
}

}  // namespace

void addShadeVerb(CLI::App& app, VerbRun& run, const GlobalOptions& global) {
  auto* shade = app.add_subcommand(
      "shade", "Run a production screen-space effect's shaders on a scene's G-buffer (Vulkan)");
  shade->require_subcommand(1);
  addShadeAoCommand(*shade, run, global);
  auto a = std::make_shared<ShadeMbArgs>();
  auto* mb = shade->add_subcommand(
      "mb",
      "Motion blur (velocity clamp + encode, TileMax, NeighborMax, reconstruction): writes "
      "DIR/SCENE.mb.TIER.exr and prints each pass's device time");
  mb->add_option("scene", a->scene, "Built-in scene, manifest, glTF, or a G-buffer *.exr")
      ->required();
  mb->add_option("--tier", a->tier, "Preset of every knob (the seed's table)")
      ->check(CLI::IsMember(motionBlurTierNames()))
      ->capture_default_str();
  addKnobOptions(mb, motionBlurKnobTable(), a->knobs);
  mb->add_option("--resolution", a->resolution, "Override the scene's WIDTH HEIGHT")->expected(2);
  mb->add_option("-o,--output", a->output, "Output folder")->capture_default_str();
  mb->add_option("--runs", a->runs, "Runs (the same bits each); times: medians after the first")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  mb->callback([&run, &global, a] { run = [&global, a] { return runShadeMb(*a, global); }; });
}

}  // namespace fxt::app
