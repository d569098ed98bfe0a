// `fxtruth truth ao SCENE`: the AO ground truth (ray traced, optionally the height-field
// reference too), through the ground-truth cache, with rays traced and rays/s.
#include <fmt/format.h>

#include <filesystem>
#include <memory>

#include "app/resolution_option.h"
#include "app/verbs.h"
#include "core/error.h"
#include "core/file_name.h"
#include "core/image_io.h"
#include "groundtruth/ao_truth.h"
#include "scenes/scene_library.h"

namespace fxt::app {

namespace {

struct TruthAoArgs {
  std::string scene;
  std::vector<double> radii;
  double targetStderr = AoSettings{}.targetStderr;
  int minSamples = AoSettings{}.minSamples;
  int maxSamples = AoSettings{}.maxSamples;
  int replicates = AoSettings{}.replicates;
  std::string sampler = "owen-sobol";
  std::string weighting = "cosine";
  std::uint32_t seed = 0;
  bool heightField = false;
  std::vector<int> resolution;
  std::string output = "out";
  std::string cache;  // empty: OUTPUT/cache, as run and sweep
  bool noCache = false;
  bool png = false;
};

void reportAoTruth(const Scene& scene, const char* what, const AoSettings& settings,
                   const AoTruth& truth, const std::filesystem::path& dir, bool png) {
  for (std::size_t j = 0; j < settings.radii.size(); ++j) {
    const Image& image = truth.result.images[j];
    double stderrSum = 0.0, samplesSum = 0.0;
    std::size_t n = 0;
    auto v = image.channel(aochannel::kVisibility);
    auto se = image.channel(aochannel::kStderr);
    auto ns = image.channel(aochannel::kSamples);
    double vSum = 0.0;
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (ns[i] == 0.0f) continue;
      ++n;
      vSum += v[i];
      stderrSum += se[i];
      samplesSum += ns[i];
    }
    const auto stem =
        dir / fmt::format("{}.{}.r{}", safeFileStem(scene.name), what, settings.radii[j]);
    writeExr(image, stem.string() + ".exr");
    if (png) writePng(image, {aochannel::kVisibility}, stem.string() + ".png");
    const double denom = static_cast<double>(std::max<std::size_t>(n, 1));
    fmt::print("{} {} r={:<6} mean V {:.4f}  mean stderr {:.5f}  mean samples {:.0f}  -> {}.exr\n",
               scene.name, what, settings.radii[j], vSum / denom, stderrSum / denom,
               samplesSum / denom, stem.string());
  }
  if (truth.fromCache) {
    fmt::print("{} {}: from the cache (no rays traced)\n", scene.name, what);
  } else {
    const auto& st = truth.result.stats;
    fmt::print("{} {}: {} {} in {:.2f} s ({:.2f} M/s)\n", scene.name, what, st.rays,
               std::string(what) == "ao" ? "rays" : "march steps", st.seconds,
               static_cast<double>(st.rays) / std::max(st.seconds, 1e-9) * 1e-6);
  }
}

int runTruthAo(const TruthAoArgs& a, const GlobalOptions& global) {
  Scene scene = loadScene(a.scene, sceneLoadOptions(global));
  if (const auto r = resolutionFrom(a.resolution)) scene.resolution = *r;
  AoSettings settings;
  settings.radii = a.radii.empty() ? scene.effects.aoRadii : a.radii;
  settings.targetStderr = a.targetStderr;
  settings.minSamples = a.minSamples;
  settings.maxSamples = a.maxSamples;
  settings.replicates = a.replicates;
  settings.sampler = parseAoSampler(a.sampler);
  settings.weighting = parseAoWeighting(a.weighting);
  settings.seed = a.seed;
  settings.validate();
  if (!scene.effects.ambientOcclusion) {
    fmt::print("note: scene '{}' does not ask for AO; computing it because you asked\n", scene.name);
  }
  std::unique_ptr<GroundTruthCache> cache;
  if (!a.noCache) {
    cache = std::make_unique<GroundTruthCache>(a.cache.empty() ? std::filesystem::path(a.output) / "cache"
                                                               : std::filesystem::path(a.cache));
  }
  EmbreeDevice device;
  RayScene rays(scene, device);
  reportAoTruth(scene, "ao", settings,
                computeAoTruth(rays, settings, AoReference::RayTraced, cache.get()), a.output, a.png);
  if (a.heightField) {
    reportAoTruth(scene, "ao-heightfield", settings,
                  computeAoTruth(rays, settings, AoReference::HeightField, cache.get()), a.output,
                  a.png);
  }
  return 0;
}

}  // namespace

void addTruthVerb(CLI::App& app, VerbRun& run, const GlobalOptions& global) {
  auto* truth = app.add_subcommand("truth", "Compute ground truth: ray-traced references");
  truth->require_subcommand(1);
  addTruthMbCommand(*truth, run, global);
  auto a = std::make_shared<TruthAoArgs>();
  auto* ao = truth->add_subcommand(
      "ao", "Hemisphere AO visibility V_r at the G-buffer's hit points, with per-pixel standard error");
  ao->add_option("scene", a->scene, "Built-in scene name, *.scene.json or .gltf/.glb")->required();
  ao->add_option("--radius", a->radii, "World-space radii (default: the scene's)")->delimiter(',');
  ao->add_option("--target-stderr", a->targetStderr, "Per-pixel standard error to stop at (0: run to --max-samples)")
      ->capture_default_str();
  ao->add_option("--min-samples", a->minSamples, "Directions per pixel before the first error check")
      ->capture_default_str();
  ao->add_option("--max-samples", a->maxSamples, "Directions per pixel at most")->capture_default_str();
  ao->add_option("--replicates", a->replicates, "Independent scrambles per pixel (the error estimate)")
      ->capture_default_str();
  ao->add_option("--sampler", a->sampler, "owen-sobol or random")->capture_default_str();
  ao->add_option("--weighting", a->weighting, "cosine, uniform or obscurance")->capture_default_str();
  ao->add_option("--seed", a->seed, "Seed of every scramble")->capture_default_str();
  ao->add_flag("--heightfield", a->heightField, "Also the height-field reference (the depth buffer alone)");
  ao->add_option("--resolution", a->resolution, "Override the scene's WIDTH HEIGHT")->expected(2);
  ao->add_option("-o,--output", a->output, "Output folder")->capture_default_str();
  ao->add_option("--cache", a->cache, "Ground-truth cache folder (default: OUTPUT/cache)");
  ao->add_flag("--no-cache", a->noCache, "Neither read nor write the cache");
  ao->add_flag("--png", a->png, "Also write V as PNG");
  ao->callback([&run, &global, a] { run = [&global, a] { return runTruthAo(*a, global); }; });
}

}  // namespace fxt::app
