// `fxtruth truth mb SCENE`: the motion-blur ground truth (shutter-integrated color with a
// per-pixel standard error) through the ground-truth cache, and the sharp frame of the same
// shutter (color, depth, velocity) beside it, with rays traced and rays/s.
#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <optional>

#include "app/resolution_option.h"
#include "app/verbs.h"
#include "core/error.h"
#include "core/file_name.h"
#include "core/image_io.h"
#include "groundtruth/mb_truth.h"
#include "scenes/scene_library.h"

namespace fxt::app {

namespace {

struct TruthMbArgs {
  std::string scene;
  std::optional<double> exposure;
  double targetStderr = MbSettings{}.targetStderr;
  int minSamples = MbSettings{}.minSamples;
  int maxSamples = MbSettings{}.maxSamples;
  int replicates = MbSettings{}.replicates;
  std::string sampler = toString(MbSettings{}.sampler);
  std::uint32_t seed = 0;
  std::vector<int> resolution;
  std::string output = "out";
  std::string cache;  // empty: OUTPUT/cache, as run and sweep
  bool noCache = false;
  bool png = false;
};

// What a motion-blur shader reads, from the same run as the ground truth.
Image sharpInputs(const Image& gbufferImage) {
  Image image(gbufferImage.width(), gbufferImage.height());
  std::vector<std::string> names(std::begin(gbuffer::kColor), std::end(gbuffer::kColor));
  names.push_back(gbuffer::kDepth);
  names.insert(names.end(), std::begin(gbuffer::kVelocity), std::end(gbuffer::kVelocity));
  for (const auto& name : names) {
    auto src = gbufferImage.channel(name);
    auto dst = image.addChannel(name);
    std::copy(src.begin(), src.end(), dst.begin());
  }
  image.metadata() = gbufferImage.metadata();
  image.metadata()["kind"] = "sharp";
  return image;
}

void reportMbTruth(const Scene& scene, const MbTruth& truth, const std::filesystem::path& dir,
                   bool png) {
  const auto stem = (dir / safeFileStem(scene.name)).string();  // a name is never a path
  writeExr(truth.blurred, stem + ".mb.exr");
  writeExr(sharpInputs(truth.sharp), stem + ".sharp.exr");
  if (png) {
    writePng(truth.blurred, {mbchannel::kColor[0], mbchannel::kColor[1], mbchannel::kColor[2]},
             stem + ".mb.png");
    writePng(truth.sharp, {gbuffer::kColor[0], gbuffer::kColor[1], gbuffer::kColor[2]},
             stem + ".sharp.png");
  }
  if (truth.sharpFrame) {
    fmt::print("scene '{}' has no motion over the shutter: ground truth = sharp frame\n", scene.name);
  }
  auto se = truth.blurred.channel(mbchannel::kStderr);
  auto ns = truth.blurred.channel(mbchannel::kSamples);
  double stderrSum = 0.0, stderrMax = 0.0, samplesSum = 0.0;
  for (std::size_t i = 0; i < se.size(); ++i) {
    stderrSum += se[i];
    stderrMax = std::max(stderrMax, static_cast<double>(se[i]));
    samplesSum += ns[i];
  }
  const double n = static_cast<double>(std::max<std::size_t>(se.size(), 1));
  fmt::print("{} mb: shutter [{}, {}] (exposure {})  mean stderr {:.5f}  max stderr {:.5f}  "
             "mean samples {:.0f}  -> {}.mb.exr\n",
             scene.name, scene.shutter.open(), scene.shutter.close(), scene.shutter.exposure,
             stderrSum / n, stderrMax, samplesSum / n, stem);
  if (truth.fromCache) {
    fmt::print("{} mb: from the cache (no rays traced)\n", scene.name);
  } else if (!truth.sharpFrame) {
    const auto& st = truth.stats;
    fmt::print("{} mb: {} rays in {:.2f} s ({:.2f} M rays/s); {} of {} pixels out of reach of "
               "anything moving (their sharp color, one ray each)\n",
               scene.name, st.rays, st.seconds, static_cast<double>(st.rays) / std::max(st.seconds, 1e-9) * 1e-6,
               st.stillPixels, se.size());
  }
  fmt::print("{} sharp frame (color, depth, velocity; same shutter): {} rays in {:.3f} s -> {}.sharp.exr\n",
             scene.name, truth.sharpStats.rays, truth.sharpStats.seconds, stem);
}

int runTruthMb(const TruthMbArgs& a, const GlobalOptions& global) {
  MbSettings settings;
  settings.exposure = a.exposure;
  settings.targetStderr = a.targetStderr;
  settings.minSamples = a.minSamples;
  settings.maxSamples = a.maxSamples;
  settings.replicates = a.replicates;
  settings.sampler = parseAoSampler(a.sampler);
  settings.seed = a.seed;
  settings.validate();
  Scene loaded = loadScene(a.scene, sceneLoadOptions(global));
  if (const auto r = resolutionFrom(a.resolution)) loaded.resolution = *r;
  // The RayScene's time steps and the sharp frame's velocity follow this shutter.
  const Scene scene = withMbShutter(std::move(loaded), settings);
  if (!scene.effects.motionBlur) {
    fmt::print("note: scene '{}' does not ask for motion blur; computing it because you asked\n",
               scene.name);
  }
  std::unique_ptr<GroundTruthCache> cache;
  if (!a.noCache) {
    cache = std::make_unique<GroundTruthCache>(a.cache.empty() ? std::filesystem::path(a.output) / "cache"
                                                               : std::filesystem::path(a.cache));
  }
  EmbreeDevice device;
  RayScene rays(scene, device);
  reportMbTruth(scene, computeMbTruth(rays, settings, cache.get()), a.output, a.png);
  return 0;
}

}  // namespace

void addTruthMbCommand(CLI::App& truth, VerbRun& run, const GlobalOptions& global) {
  auto a = std::make_shared<TruthMbArgs>();
  auto* mb = truth.add_subcommand(
      "mb", "Motion blur: the shaded color averaged over the open shutter at each pixel center, "
            "with per-pixel standard error, and the sharp frame (color, depth, velocity) beside it");
  mb->add_option("scene", a->scene, "Built-in scene name, *.scene.json or .gltf/.glb")->required();
  mb->add_option("--exposure", a->exposure,
                 "Shutter length in frames, [0, 1], about the scene's shutter center (default: the scene's)");
  mb->add_option("--target-stderr", a->targetStderr,
                 "Per-pixel standard error (worst of R, G, B) to stop at (0: run to --max-samples)")
      ->capture_default_str();
  mb->add_option("--min-samples", a->minSamples, "Shutter times per pixel before the first error check")
      ->capture_default_str();
  mb->add_option("--max-samples", a->maxSamples, "Shutter times per pixel at most")->capture_default_str();
  mb->add_option("--replicates", a->replicates, "Independent scrambles per pixel (the error estimate)")
      ->capture_default_str();
  mb->add_option("--sampler", a->sampler, "owen-sobol or random")->capture_default_str();
  mb->add_option("--seed", a->seed, "Seed of every scramble")->capture_default_str();
  mb->add_option("--resolution", a->resolution, "Override the scene's WIDTH HEIGHT")->expected(2);
  mb->add_option("-o,--output", a->output, "Output folder")->capture_default_str();
  mb->add_option("--cache", a->cache, "Ground-truth cache folder (default: OUTPUT/cache)");
  mb->add_flag("--no-cache", a->noCache, "Neither read nor write the cache");
  mb->add_flag("--png", a->png, "Also write the blurred and the sharp color as PNG");
  mb->callback([&run, &global, a] { run = [&global, a] { return runTruthMb(*a, global); }; });
}

}  // namespace fxt::app
