// `fxtruth gbuffer SCENE... -o DIR`: the G-buffer EXR of each scene (and optional PNG previews).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>

#include "app/resolution_option.h"
#include "app/verbs.h"
#include "core/error.h"
#include "core/file_name.h"
#include "core/image_io.h"
#include "groundtruth/gbuffer.h"
#include "scenes/scene_library.h"

namespace fxt::app {

namespace {

struct GBufferArgs {
  std::vector<std::string> scenes;
  bool all = false;
  std::string output = "out";
  std::vector<int> resolution;
  bool png = false;
};

void writePreviews(const Image& g, const std::filesystem::path& stem) {
  writePng(g, {gbuffer::kColor[0], gbuffer::kColor[1], gbuffer::kColor[2]},
           stem.string() + ".color.png");
  // Normals mapped from [-1, 1] to [0, 1] for viewing.
  Image n(g.width(), g.height());
  for (int c = 0; c < 3; ++c) {
    auto src = g.channel(gbuffer::kNormal[c]);
    auto dst = n.addChannel(gbuffer::kNormal[c]);
    for (std::size_t i = 0; i < src.size(); ++i) dst[i] = 0.5f * src[i] + 0.5f;
  }
  writePng(n, {gbuffer::kNormal[0], gbuffer::kNormal[1], gbuffer::kNormal[2]},
           stem.string() + ".normal.png");
}

int runGBuffer(const GBufferArgs& args, const GlobalOptions& global) {
  std::vector<std::string> names = args.scenes;
  if (args.all) {
    for (const auto& s : builtinScenes()) names.push_back(s.name);
  }
  if (names.empty()) throw makeError("gbuffer: name at least one scene, or pass --all");
  EmbreeDevice device;
  const std::filesystem::path dir = args.output;
  for (const auto& name : names) {
    Scene scene = loadScene(name, sceneLoadOptions(global));
    if (const auto r = resolutionFrom(args.resolution)) scene.resolution = *r;
    RayScene rays(scene, device);
    GBufferStats stats;
    Image g = renderGBuffer(rays, &stats);
    const auto stem = dir / safeFileStem(scene.name);  // a name is never a path
    writeExr(g, stem.string() + ".gbuffer.exr");
    if (args.png) writePreviews(g, stem);
    fmt::print("{:<14} {}x{}  {} rays in {:.3f} s ({:.2f} Mrays/s), BVH {:.3f} s -> {}\n",
               scene.name, scene.resolution.x, scene.resolution.y, stats.rays, stats.seconds,
               static_cast<double>(stats.rays) / std::max(stats.seconds, 1e-9) * 1e-6,
               rays.buildSeconds(), stem.string() + ".gbuffer.exr");
  }
  return 0;
}

}  // namespace

void addGBufferVerb(CLI::App& app, VerbRun& run, const GlobalOptions& global) {
  auto args = std::make_shared<GBufferArgs>();
  auto* cmd = app.add_subcommand(
      "gbuffer",
      "Render the G-buffer at the shutter center: color, linear depth, position, normal, ids and "
      "velocity, as one EXR per scene");
  cmd->add_option("scenes", args->scenes,
                  "Built-in scene names, *.scene.json manifests or .gltf/.glb files");
  cmd->add_flag("--all", args->all, "Every built-in scene");
  cmd->add_option("-o,--output", args->output, "Output folder")->capture_default_str();
  cmd->add_option("--resolution", args->resolution, "Override the scene's WIDTH HEIGHT")
      ->expected(2);
  cmd->add_flag("--png", args->png, "Also write color and normal previews as PNG");
  cmd->callback([&run, &global, args] { run = [&global, args] { return runGBuffer(*args, global); }; });
}

}  // namespace fxt::app
