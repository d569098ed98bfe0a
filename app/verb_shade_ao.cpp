// `fxtruth shade ao SCENE --tier current-gen|dx11 [knobs]`: the scene's G-buffer through the
// screen-space AO shaders on Vulkan; writes the visibility EXR (ao.V, ao.mask) and prints each
// pass's device time.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <optional>
#include <span>

#include "app/pass_times.h"
#include "app/resolution_option.h"
#include "app/verbs.h"
#include "core/error.h"
#include "core/image_io.h"
#include "effects/ao/ao_effect.h"
#include "effects/vulkan/glsl_compiler.h"
#include "effects/vulkan/vulkan_context.h"
#include "groundtruth/gbuffer.h"
#include "scenes/scene_library.h"

namespace fxt::app {

namespace {

// Unset options keep the tier's value.
struct ShadeAoArgs {
  std::string scene;
  std::string tier = "current-gen";
  std::optional<int> taps;
  std::optional<bool> mirrored;
  std::optional<double> radius;
  std::optional<double> pixelClamp;
  bool noPixelClamp = false;
  std::optional<double> bias;
  std::optional<double> intensity;
  std::optional<double> turns;
  std::optional<bool> rotation;
  std::optional<int> mipLevels;
  std::optional<int> mipOffset;
  std::optional<std::string> falloff;
  std::optional<std::string> normals;
  std::optional<int> blurRadius;
  std::optional<double> blurSensitivity;
  std::optional<std::string> depthFormat;
  std::optional<bool> reversedZ;
  std::optional<std::string> normalEncoding;
  std::vector<int> resolution;
  std::string output = "out";
  int runs = 3;
};

AoEffectSettings settingsFrom(const ShadeAoArgs& a) {
  AoEffectSettings s = aoTier(a.tier);
  bool custom = false;
  const auto take = [&custom](auto& field, const auto& option) {
    if (!option) return;
    field = *option;
    custom = true;
  };
  take(s.taps, a.taps);
  take(s.mirroredTaps, a.mirrored);
  take(s.radius, a.radius);
  if (a.pixelClamp && a.noPixelClamp) throw makeError("--pixel-clamp and --no-pixel-clamp: pick one");
  if (a.pixelClamp) s.pixelClamp = *a.pixelClamp, custom = true;
  if (a.noPixelClamp) s.pixelClamp.reset(), custom = true;
  if (a.bias) s.bias = *a.bias, custom = true;
  take(s.intensity, a.intensity);
  if (a.turns) s.spiralTurns = *a.turns, custom = true;
  take(s.randomRotation, a.rotation);
  take(s.mipLevels, a.mipLevels);
  take(s.mipOffsetLog2, a.mipOffset);
  if (a.falloff) s.falloff = parseFalloff(*a.falloff), custom = true;
  if (a.normals) s.normalSource = parseNormalSource(*a.normals), custom = true;
  take(s.blurRadius, a.blurRadius);
  take(s.blurDepthSensitivity, a.blurSensitivity);
  if (a.depthFormat) s.depthFormat = parseDepthFormat(*a.depthFormat), custom = true;
  take(s.reversedZ, a.reversedZ);
  if (a.normalEncoding) s.normalEncoding = parseNormalEncoding(*a.normalEncoding), custom = true;
  if (custom) s.name = a.tier + "-custom";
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
  const AoEffectSettings settings = settingsFrom(a);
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

  const auto path = std::filesystem::path(a.output) / fmt::format("{}.ao.{}.exr", name, settings.name);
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
  ao->add_option("--taps", a->taps, "Depth reads per pixel, 1..64 (even when mirrored)");
  ao->add_option("--mirrored", a->mirrored, "Mirror each spiral tap through the center (true/false)");
  ao->add_option("--radius", a->radius, "AO radius, world units");
  ao->add_option("--pixel-clamp", a->pixelClamp, "Longest screen radius, px");
  ao->add_flag("--no-pixel-clamp", a->noPixelClamp, "No screen-radius clamp");
  ao->add_option("--bias", a->bias, "Falloff bias, [0, 1) (default: the falloff's)");
  ao->add_option("--intensity", a->intensity, "V = 1 - intensity * normalized sum, [0, 1000]");
  ao->add_option("--turns", a->turns, "Spiral turns (default: chosen for the tap count)");
  ao->add_option("--rotation", a->rotation, "Rotate the spiral per pixel (true/false)");
  ao->add_option("--mip-levels", a->mipLevels, "Depth pyramid levels, 1 (full resolution) .. 16");
  ao->add_option("--mip-offset", a->mipOffset, "SAO's q: level = floor(log2 ssR) - q, 0..10");
  ao->add_option("--falloff", a->falloff, "seed | alchemy | sao");
  ao->add_option("--normals", a->normals, "gbuffer | depth (derived from the depth buffer)");
  ao->add_option("--blur-radius", a->blurRadius, "Bilateral blur taps per side, px, 0..16");
  ao->add_option("--blur-sensitivity", a->blurSensitivity,
                 "Blur tap weight 0 at a relative depth difference of 1 / this");
  ao->add_option("--depth-format", a->depthFormat, "linear | d24 | d32f (emulated depth buffer)");
  ao->add_option("--reversed-z", a->reversedZ, "Reversed device depth (true/false; d24 / d32f)");
  ao->add_option("--normal-encoding", a->normalEncoding, "float | oct8 (emulated normal target)");
  ao->add_option("--resolution", a->resolution, "Override the scene's WIDTH HEIGHT")->expected(2);
  ao->add_option("-o,--output", a->output, "Output folder")->capture_default_str();
  ao->add_option("--runs", a->runs, "Runs (the same bits each); times: medians after the first")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  ao->callback([&run, &global, a] { run = [&global, a] { return runShadeAo(*a, global); }; });
}

}  // namespace fxt::app
