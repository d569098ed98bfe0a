#include "pipeline/sweep_runner.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <map>
#include <memory>
#include <fstream>
#include <set>

#include "core/content_hash.h"
#include "core/error.h"
#include "core/image_io.h"
#include "core/timer.h"
#include "effects/ao/ao_effect.h"
#include "effects/motionblur/motion_blur_effect.h"
#include "effects/vulkan/glsl_compiler.h"
#include "effects/vulkan/vulkan_context.h"
#include "groundtruth/ao_truth.h"
#include "groundtruth/mb_truth.h"
#include "metrics/ao_decomposition.h"
#include "metrics/comparison.h"
#include "pipeline/ao_knobs.h"
#include "pipeline/mb_knobs.h"
#include "pipeline/row_store.h"
#include "pipeline/versions.h"
#include "scenes/scene_hash.h"
#include "scenes/scene_library.h"

namespace fxt {

namespace fs = std::filesystem;

namespace {

// Bumped whenever the comparison (masks, metrics, columns) changes what a stored row says.
constexpr const char* kRowVersion = "rows-2";

Scene prepareScene(const std::string& name, const SweepSpec& spec) {
  Scene scene = loadScene(name);
  if (spec.resolution) scene.resolution = *spec.resolution;
  return withMbShutter(std::move(scene), spec.mbTruth);
}

bool runsMotionBlur(const Scene& scene, const SweepSpec& spec) {
  return scene.effects.motionBlur && !spec.motionBlur.empty();
}

bool runsAo(const Scene& scene, const SweepSpec& spec) {
  return scene.effects.ambientOcclusion && !spec.ao.empty();
}

// One AO shader run: its settings (radius resolved) and which radius of the truth it meets.
struct AoJob {
  AoEffectSettings settings;
  std::size_t radiusIndex = 0;
};

// Every AO setting at its radius (a setting without one runs at each of the scene's radii),
// and the truth's settings: one trace to the union of the radii.
std::vector<AoJob> aoJobs(const Scene& scene, const SweepSpec& spec, AoSettings& truth) {
  std::vector<std::pair<AoEffectSettings, double>> runs;
  for (std::size_t i = 0; i < spec.ao.size(); ++i) {
    const std::string where = fmt::format("ao[{}]", i);
    const nlohmann::json* r = spec.ao[i].knob("radius");
    const std::vector<double> radii = r ? std::vector<double>{r->is_number() ? r->get<double>() : 0.0}
                                        : scene.effects.aoRadii;
    for (double radius : radii) {
      AoEffectSettings settings = aoSettingsFrom(spec.ao[i], radius, where);
      runs.emplace_back(std::move(settings), settings.radius);
    }
  }
  truth = spec.aoTruth;
  truth.radii.clear();
  for (const auto& [_, radius] : runs) truth.radii.push_back(radius);
  std::sort(truth.radii.begin(), truth.radii.end());
  truth.radii.erase(std::unique(truth.radii.begin(), truth.radii.end()), truth.radii.end());
  std::vector<AoJob> jobs;
  for (auto& [settings, radius] : runs) {
    const auto at = std::lower_bound(truth.radii.begin(), truth.radii.end(), radius);
    jobs.push_back({std::move(settings), static_cast<std::size_t>(at - truth.radii.begin())});
  }
  return jobs;
}

std::string fileSafe(std::string s) {
  for (char& c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-' && c != '_') c = '_';
  }
  return s;
}

// all, edges, moving, static. "moving" is where the sharp frame moves by more than half a
// pixel, grown by the largest blur radius: the blur smears over the still background there,
// and that halo is where a reconstruction filter errs most.
std::vector<metrics::Mask> imageMasks(const Image& gbuffer) {
  const int w = gbuffer.width(), h = gbuffer.height();
  std::vector<metrics::Mask> masks;
  masks.emplace_back("all", w, h, true);
  masks.push_back(metrics::edgeMask(gbuffer, gbuffer::kDepth));
  metrics::Mask moving = metrics::movingMask(gbuffer, {gbuffer::kVelocity[0], gbuffer::kVelocity[1]});
  double reach = 0.0;
  auto vx = gbuffer.channel(gbuffer::kVelocity[0]);
  auto vy = gbuffer.channel(gbuffer::kVelocity[1]);
  for (std::size_t i = 0; i < vx.size(); ++i) reach = std::max(reach, std::hypot(double(vx[i]), double(vy[i])));
  moving = metrics::dilate(moving, static_cast<int>(std::min(64.0, std::ceil(reach))));
  moving.rename("moving");
  masks.push_back(moving);
  masks.push_back(metrics::subtract(masks.front(), moving, "static"));
  return masks;
}

void addComparison(ResultRow& row, const metrics::ComparisonResult& result) {
  for (const auto& r : result.rows) {
    const std::string m = r.mask + ".";
    row.set(m + "pixels", static_cast<std::int64_t>(r.pixels));
    if (r.error) {
      row.set(m + "rmse", r.error->rmse).set(m + "mae", r.error->mae).set(m + "bias", r.error->bias);
      row.set(m + "max", r.error->maxAbs).set(m + "p50", r.error->p50).set(m + "p95", r.error->p95);
      row.set(m + "p99", r.error->p99).set(m + "psnr", r.error->psnr);
    }
    if (r.ssim) row.set(m + "ssim", *r.ssim);
    if (r.flip) row.set(m + "flip", *r.flip);
    if (r.noiseAware) {
      row.set(m + "mse_noise_aware", r.noiseAware->mse)
          .set(m + "mse_noise_aware_lo", r.noiseAware->lower)
          .set(m + "mse_noise_aware_hi", r.noiseAware->upper)
          .set(m + "gt_variance", r.noiseAware->meanReferenceVariance)
          .set(m + "resolved", r.noiseAware->resolved);
    }
    if (r.affine) {
      row.set(m + "affine_gain", r.affine->gain)
          .set(m + "affine_offset", r.affine->offset)
          .set(m + "affine_rmse", r.affine->rmseAfter)
          .set(m + "affine_explained", r.affine->explainedShare);
    }
  }
}

void addPassTimes(ResultRow& row, const std::vector<vk::PassTime>& times) {
  double total = 0.0;
  for (const auto& t : times) {
    row.set("ms." + t.pass, t.nanoseconds * 1e-6);
    total += t.nanoseconds;
  }
  row.set("ms", total * 1e-6);
}

void addImageStats(ResultRow& row, const std::string& prefix, const Image& image,
                   const char* stderrChannel, const char* samplesChannel) {
  auto se = image.channel(stderrChannel);
  auto n = image.channel(samplesChannel);
  double seSum = 0.0, nSum = 0.0, seMax = 0.0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < se.size(); ++i) {
    if (!std::isfinite(se[i])) continue;
    seSum += se[i];
    nSum += n[i];
    seMax = std::max(seMax, double(se[i]));
    ++count;
  }
  const double d = static_cast<double>(std::max<std::size_t>(count, 1));
  row.set(prefix + "stderr_mean", seSum / d).set(prefix + "stderr_max", seMax).set(prefix + "samples_mean", nSum / d);
}

// Everything a run needs once: the Vulkan device, the compiler, the stores.
struct Session {
  const SweepSpec& spec;
  const RunOptions& options;
  GroundTruthCache cache;
  RowStore rows;
  std::unique_ptr<vk::VulkanContext> vulkan;
  std::unique_ptr<vk::GlslCompiler> compiler;
  Versions versions;
  EmbreeDevice embree;

  Session(const SweepSpec& s, const RunOptions& o)
      : spec(s), options(o), cache(o.cache), rows(o.cache / "rows") {
    vk::VulkanOptions vo;
    vo.device = o.device;
    vulkan = std::make_unique<vk::VulkanContext>(vo);
    compiler = std::make_unique<vk::GlslCompiler>(o.shaders.empty() ? vk::builtinShaderDir() : o.shaders);
    versions = collectVersions(vulkan->info().describe(), compiler->root());
  }
};

// What a motion-blur row is compared against: the integrated truth, or the sharp frame.
std::string mbTruthKeyOf(const Scene& scene, const SweepSpec& spec, bool sharpFrame) {
  return sharpFrame ? "sharp:" + sceneContentHash(scene) : mbTruthKey(scene, spec.mbTruth);
}

std::string mbRowKey(const Session& session, const std::string& truthKey, const MotionBlurSettings& s) {
  ContentHash h;
  h.text(kRowVersion).text(truthKey).text("motion_blur").text(describe(s)).text(s.name);
  h.text(session.versions.shadersHash).text(session.versions.device).text(session.versions.fxtruth);
  return h.hex();
}

ResultRow motionBlurRow(Session& session, const Scene& scene, const MbTruth& truth,
                        const MotionBlurSettings& settings, const MotionBlurInputs& inputs,
                        SweepOutcome& outcome) {
  Stopwatch shaderWatch;
  const MotionBlurEffect effect(*session.vulkan, *session.compiler, settings);
  (void)effect.run(inputs);  // warm-up: the first dispatch may still compile
  const MotionBlurRun run = effect.run(inputs);
  const Image candidate = motionBlurImage(effect, run);
  outcome.shaderSeconds += shaderWatch.seconds();

  Stopwatch metricWatch;
  metrics::ComparisonConfig config;
  config.referenceChannels = {mbchannel::kColor[0], mbchannel::kColor[1], mbchannel::kColor[2]};
  config.candidateChannels = {mbchannels::kColor[0], mbchannels::kColor[1], mbchannels::kColor[2]};
  config.referenceStderrChannels = {mbchannel::kStderrChannel[0], mbchannel::kStderrChannel[1],
                                    mbchannel::kStderrChannel[2]};
  config.masks = imageMasks(truth.sharp);
  config.errorMaps = session.options.images;
  // The truth's per-pixel errors come from its replicates; the sharp frame has none.
  if (!truth.sharpFrame) config.noiseAware.stderrDegreesOfFreedom = session.spec.mbTruth.replicates - 1;
  const metrics::ComparisonResult result = metrics::compare(truth.blurred, candidate, config);
  outcome.metricSeconds += metricWatch.seconds();

  const MotionBlurParams params = resolveMotionBlur(settings, inputs.width(), inputs.height());
  ResultRow row;
  row.set("scene", scene.name).set("effect", "motion_blur").set("setting", settings.name);
  row.set("width", std::int64_t{scene.resolution.x}).set("height", std::int64_t{scene.resolution.y});
  row.set("exposure", scene.shutter.exposure);
  row.set("taps", std::int64_t{settings.taps});
  row.set("max_radius_px", settings.maxRadius.pixels(inputs.height()));
  row.set("tile_size_px", settings.tileSize ? settings.tileSize->pixels(inputs.height())
                                            : settings.maxRadius.pixels(inputs.height()));
  row.set("jitter", jitterName(settings.jitter));
  row.set("soft_depth_extent", settings.softDepthExtent).set("center_weight", settings.centerWeight);
  row.set("velocity_encoding", encodingName(settings.velocityEncoding));
  row.set("branch_on_velocity", settings.branchOnVelocity).set("alternate_velocities", settings.alternateVelocities);
  (void)params;
  addComparison(row, result);
  addPassTimes(row, run.passTimes);
  row.set("taps_x_pixels", static_cast<double>(settings.taps) * inputs.width() * inputs.height());
  if (!run.health.clean()) row.set("input_replaced", run.health.describe());
  if (truth.sharpFrame) {
    row.set("gt.sharp_frame", true);
  } else {
    addImageStats(row, "gt.", truth.blurred, mbchannel::kStderr, mbchannel::kSamples);
  }
  row.set("gt.rays", static_cast<std::int64_t>(truth.stats.rays)).set("gt.seconds", truth.stats.seconds);
  row.set("gt.from_cache", truth.fromCache);
  session.versions.addTo(row);

  if (session.options.images) {
    const fs::path stem = session.options.output / "images" /
                          fmt::format("{}.motion_blur.{}", scene.name, fileSafe(settings.name));
    writeExr(candidate, stem.string() + ".exr");
    if (result.errorMaps) writeExr(*result.errorMaps, stem.string() + ".error.exr");
  }
  return row;
}

// A finished comparison from the row store, or `compute()` run now and stored: the one step
// that makes a rerun, or a run after an interrupt, redo only what is missing.
template <typename Compute>
void addRow(Session& session, const std::string& key, SweepOutcome& outcome, Compute&& compute) {
  if (auto stored = session.rows.load(key)) {
    outcome.rows.add(std::move(*stored));
    ++outcome.rowsReused;
    return;
  }
  ResultRow row = compute();
  session.rows.store(key, row);
  outcome.rows.add(std::move(row));
  ++outcome.rowsComputed;
}

std::string aoRowKey(const Session& session, const std::string& truthKey, const std::string& heightFieldKey,
                     const AoEffectSettings& s) {
  ContentHash h;
  h.text(kRowVersion).text(truthKey).text(heightFieldKey).text("ao").text(describe(s)).text(s.name);
  h.value(s.radius);
  h.text(session.versions.shadersHash).text(session.versions.device).text(session.versions.fxtruth);
  return h.hex();
}

ResultRow aoRow(Session& session, const Scene& scene, const Image& gbuffer, const Image& truth,
                const Image* heightField, const AoEffectSettings& settings,
                const AoEffectInputs& inputs, bool truthFromCache, SweepOutcome& outcome) {
  Stopwatch shaderWatch;
  const AoEffect effect(*session.vulkan, *session.compiler, settings);
  (void)effect.run(inputs);  // warm-up: the first dispatch may still compile
  const AoEffectRun run = effect.run(inputs);
  const Image candidate = aoEffectImage(effect, run);
  outcome.shaderSeconds += shaderWatch.seconds();

  Stopwatch metricWatch;
  metrics::ComparisonConfig config;
  config.referenceChannels = {aochannel::kVisibility};
  config.candidateChannels = {aochannels::kVisibility};
  config.referenceStderrChannels = {aochannel::kStderr};
  config.masks = imageMasks(gbuffer);  // intersected with the truth's valid pixels: sky is out
  config.errorMaps = session.options.images;
  config.noiseAware.stderrDegreesOfFreedom = session.spec.aoTruth.replicates - 1;
  const metrics::ComparisonResult result = metrics::compare(truth, candidate, config);
  std::optional<metrics::AoDecomposition> parts;
  if (heightField) {
    const metrics::Mask both = metrics::intersect(metrics::validMask(truth, {aochannel::kVisibility}),
                                                  metrics::validMask(*heightField, {aochannel::kVisibility}),
                                                  "valid");
    if (both.count() > 0) {
      parts = metrics::decomposeAoError(metrics::channelSet(truth, {aochannel::kVisibility}),
                                        metrics::channelSet(*heightField, {aochannel::kVisibility}),
                                        metrics::channelSet(candidate, {aochannels::kVisibility}), both);
    }
  }
  outcome.metricSeconds += metricWatch.seconds();

  ResultRow row;
  row.set("scene", scene.name).set("effect", "ao").set("setting", settings.name);
  row.set("width", std::int64_t{scene.resolution.x}).set("height", std::int64_t{scene.resolution.y});
  row.set("radius", settings.radius).set("taps", std::int64_t{settings.taps});
  row.set("mirrored_taps", settings.mirroredTaps);
  row.set("pixel_clamp", settings.pixelClamp ? *settings.pixelClamp : std::numeric_limits<double>::quiet_NaN());
  row.set("bias", aoBias(settings)).set("intensity", settings.intensity);
  row.set("spiral_turns", settings.spiralTurns ? *settings.spiralTurns : std::numeric_limits<double>::quiet_NaN());
  row.set("random_rotation", settings.randomRotation);
  row.set("mip_levels", std::int64_t{settings.mipLevels}).set("mip_offset", std::int64_t{settings.mipOffsetLog2});
  row.set("falloff", falloffName(settings.falloff)).set("normals", normalSourceName(settings.normalSource));
  row.set("blur_radius", std::int64_t{settings.blurRadius}).set("blur_depth_sensitivity", settings.blurDepthSensitivity);
  row.set("depth_format", depthFormatName(settings.depthFormat)).set("reversed_z", settings.reversedZ);
  row.set("normal_encoding", normalEncodingName(settings.normalEncoding));
  addComparison(row, result);
  if (parts) {
    row.set("screen_limit.rmse", parts->screenLimit.rmse).set("screen_limit.bias", parts->screenLimit.bias);
    row.set("shader_vs_heightfield.rmse", parts->shaderError.rmse).set("shader_vs_heightfield.bias", parts->shaderError.bias);
    row.set("decomposition.cross", parts->crossTerm);
  }
  addPassTimes(row, run.passTimes);
  row.set("taps_x_pixels", static_cast<double>(settings.taps) * inputs.width() * inputs.height());
  if (!run.health.clean()) row.set("input_replaced", run.health.describe());
  addImageStats(row, "gt.", truth, aochannel::kStderr, aochannel::kSamples);
  row.set("gt.from_cache", truthFromCache);
  session.versions.addTo(row);

  if (session.options.images) {
    const fs::path stem = session.options.output / "images" /
                          fmt::format("{}.ao.r{}.{}", scene.name, settings.radius, fileSafe(settings.name));
    writeExr(candidate, stem.string() + ".exr");
    if (result.errorMaps) writeExr(*result.errorMaps, stem.string() + ".error.exr");
  }
  return row;
}

void runAo(Session& session, const Scene& scene, const RayScene& rays, const Image& gbuffer,
           SweepOutcome& outcome) {
  AoSettings truthSettings;
  const std::vector<AoJob> jobs = aoJobs(scene, session.spec, truthSettings);
  Stopwatch truthWatch;
  const AoTruth truth = computeAoTruth(rays, truthSettings, AoReference::RayTraced, &session.cache, &gbuffer);
  std::optional<AoTruth> heightField;
  if (session.spec.heightField) {
    heightField = computeAoTruth(rays, truthSettings, AoReference::HeightField, &session.cache, &gbuffer);
  }
  (truth.fromCache ? outcome.truthReused : outcome.truthComputed) += 1;
  if (heightField) (heightField->fromCache ? outcome.truthReused : outcome.truthComputed) += 1;
  outcome.groundTruthSeconds += truthWatch.seconds();
  if (session.options.images) {
    for (std::size_t j = 0; j < truthSettings.radii.size(); ++j) {
      const fs::path dir = session.options.output / "images";
      writeExr(truth.result.images[j], dir / fmt::format("{}.truth.ao.r{}.exr", scene.name, truthSettings.radii[j]));
      if (heightField) {
        writeExr(heightField->result.images[j],
                 dir / fmt::format("{}.heightfield.ao.r{}.exr", scene.name, truthSettings.radii[j]));
      }
    }
  }
  const AoCamera camera = aoCamera(scene.worldTransform(scene.camera.node, scene.shutter.center),
                                   scene.camera.fovYDegrees, scene.camera.nearPlane, scene.camera.farPlane);
  std::optional<AoEffectInputs> inputs;
  for (const AoJob& job : jobs) {
    const std::size_t j = job.radiusIndex;
    const std::string key =
        aoRowKey(session, aoTruthKey(scene, truthSettings, j, AoReference::RayTraced),
                 heightField ? aoTruthKey(scene, truthSettings, j, AoReference::HeightField) : "", job.settings);
    addRow(session, key, outcome, [&] {
      if (!inputs) inputs = aoEffectInputs(gbuffer, camera);
      return aoRow(session, scene, gbuffer, truth.result.images[j],
                   heightField ? &heightField->result.images[j] : nullptr, job.settings, *inputs,
                   truth.fromCache, outcome);
    });
  }
}

void runScene(Session& session, const std::string& name, SweepOutcome& outcome) {
  const SweepSpec& spec = session.spec;
  const Scene scene = prepareScene(name, spec);
  const bool ao = runsAo(scene, spec);
  const bool mb = runsMotionBlur(scene, spec);
  if (!ao && !mb) {
    spdlog::info("{}: nothing in this sweep applies (asks for{}{})", scene.name,
                 scene.effects.ambientOcclusion ? " ao" : "", scene.effects.motionBlur ? " motion_blur" : "");
    return;
  }
  RayScene rays(scene, session.embree);
  if (!mb) {
    Stopwatch watch;
    const Image gbuffer = renderGBuffer(rays);
    outcome.groundTruthSeconds += watch.seconds();
    if (session.options.images) {
      writeExr(gbuffer, session.options.output / "images" / fmt::format("{}.gbuffer.exr", scene.name));
    }
    runAo(session, scene, rays, gbuffer, outcome);
    return;
  }
  Stopwatch truthWatch;
  const MbTruth truth = computeMbTruth(rays, spec.mbTruth, &session.cache);
  if (truth.sharpFrame) spdlog::info("{}: no motion over the shutter: ground truth = sharp frame", scene.name);
  (truth.fromCache ? outcome.truthReused : outcome.truthComputed) += 1;
  outcome.groundTruthSeconds += truthWatch.seconds();
  if (session.options.images) {
    const fs::path dir = session.options.output / "images";
    writeExr(truth.blurred, dir / fmt::format("{}.truth.mb.exr", scene.name));
    writeExr(truth.sharp, dir / fmt::format("{}.gbuffer.exr", scene.name));
  }
  // The sharp frame is the G-buffer both effects read.
  if (ao) runAo(session, scene, rays, truth.sharp, outcome);

  const std::string truthKey = mbTruthKeyOf(scene, spec, truth.sharpFrame);
  std::optional<MotionBlurInputs> inputs;
  for (std::size_t i = 0; i < spec.motionBlur.size(); ++i) {
    const MotionBlurSettings settings =
        motionBlurSettingsFrom(spec.motionBlur[i], fmt::format("motion_blur[{}]", i));
    const std::string key = mbRowKey(session, truthKey, settings);
    addRow(session, key, outcome, [&] {
      if (!inputs) inputs = motionBlurInputs(truth.sharp);
      return motionBlurRow(session, scene, truth, settings, *inputs, outcome);
    });
  }
}

std::string formatSummaryTableImpl(const ResultTable& rows);

void writeSummary(const SweepSpec& spec, const SweepOutcome& o, const Versions& v, const fs::path& path) {
  std::string md = fmt::format("# fxtruth {}\n\n", spec.name);
  md += fmt::format("{} rows ({} computed, {} reused from the store); ground truth: {} computed, {} "
                    "from the cache.\n\n",
                    o.rows.rows().size(), o.rowsComputed, o.rowsReused, o.truthComputed, o.truthReused);
  md += "Errors are over all pixels of the image (`all.*` columns; edges, moving and static pixels "
        "are in results.csv). ms: device time of the shader passes.\n\n";
  md += formatSummaryTableImpl(o.rows);
  md += "\n## Accuracy vs time: the Pareto front per scene and effect (RMSE vs ms)\n\n";
  md += formatSummaryTableImpl(o.pareto);
  const double t = std::max(o.totalSeconds, 1e-9);
  md += fmt::format("\n## Where the time went\n\n| part | seconds | share |\n|---|---|---|\n"
                    "| ground truth (G-buffers, integration) | {:.2f} | {:.0f}% |\n"
                    "| shaders (host wall time) | {:.2f} | {:.0f}% |\n| metrics | {:.2f} | {:.0f}% |\n"
                    "| total | {:.2f} | |\n",
                    o.groundTruthSeconds, 100 * o.groundTruthSeconds / t, o.shaderSeconds,
                    100 * o.shaderSeconds / t, o.metricSeconds, 100 * o.metricSeconds / t, o.totalSeconds);
  md += fmt::format("\n## Versions\n\nfxtruth {}, Embree {}, glslang {}, shaders {}, device {}\n",
                    v.fxtruth, v.embree, v.glslang, v.shadersHash, v.device);
  fs::create_directories(path.parent_path());
  std::ofstream(path) << md;
}

ResultTable paretoTable(const ResultTable& rows) {
  ResultTable front;
  std::map<std::pair<std::string, std::string>, std::vector<ResultRow>> groups;
  for (const auto& r : rows.rows()) groups[{r.text("scene"), r.text("effect")}].push_back(r);
  for (const auto& [_, group] : groups) {
    for (std::size_t i : paretoFront(group, "all.rmse", "ms")) front.add(group[i]);
  }
  return front;
}

}  // namespace

std::vector<PlanStep> planSweep(const SweepSpec& spec, const RunOptions& options) {
  Session session(spec, options);  // the row keys name the device and the shaders' hash
  const GroundTruthCache& cache = session.cache;
  std::vector<PlanStep> steps;
  for (const auto& name : spec.scenes) {
    const Scene scene = prepareScene(name, spec);
    const bool ao = runsAo(scene, spec);
    const bool mb = runsMotionBlur(scene, spec);
    if (!ao && !mb) {
      steps.push_back({scene.name, "-", "skipped: asks for no effect this sweep has settings for"});
      continue;
    }
    steps.push_back({scene.name, "gbuffer", "to run (one ray per pixel)"});
    if (ao) {
      AoSettings truth;
      const std::vector<AoJob> jobs = aoJobs(scene, spec, truth);
      auto allCached = [&](AoReference ref) {
        for (std::size_t j = 0; j < truth.radii.size(); ++j) {
          if (!cache.contains(aoTruthKey(scene, truth, j, ref))) return false;
        }
        return true;
      };
      std::string radii;
      for (double r : truth.radii) radii += (radii.empty() ? "" : ",") + fmt::format("{}", r);
      steps.push_back({scene.name, "truth ao r=" + radii, allCached(AoReference::RayTraced) ? "cached" : "to run"});
      if (spec.heightField) {
        steps.push_back({scene.name, "truth ao-heightfield r=" + radii,
                         allCached(AoReference::HeightField) ? "cached" : "to run"});
      }
      for (const AoJob& job : jobs) {
        const std::size_t j = job.radiusIndex;
        const std::string key = aoRowKey(
            session, aoTruthKey(scene, truth, j, AoReference::RayTraced),
            spec.heightField ? aoTruthKey(scene, truth, j, AoReference::HeightField) : "", job.settings);
        steps.push_back({scene.name, fmt::format("shade+compare ao {} r={}", job.settings.name, job.settings.radius),
                         session.rows.contains(key) ? "stored" : "to run"});
      }
    }
    if (!mb) continue;
    const bool sharp = mbTruthIsSharpFrame(scene);
    if (sharp) {
      steps.push_back({scene.name, "truth mb", "skipped: no motion over the shutter, truth = sharp frame"});
    } else {
      steps.push_back({scene.name, "truth mb",
                       cache.contains(mbTruthKey(scene, spec.mbTruth)) ? "cached" : "to run"});
    }
    const std::string truthKey = mbTruthKeyOf(scene, spec, sharp);
    for (std::size_t i = 0; i < spec.motionBlur.size(); ++i) {
      const auto s = motionBlurSettingsFrom(spec.motionBlur[i], fmt::format("motion_blur[{}]", i));
      steps.push_back({scene.name, "shade+compare motion_blur " + s.name,
                       session.rows.contains(mbRowKey(session, truthKey, s)) ? "stored" : "to run"});
    }
  }
  return steps;
}

SweepOutcome runSweep(const SweepSpec& spec, const RunOptions& options) {
  Stopwatch total;
  Session session(spec, options);
  spdlog::info("sweep '{}': {} scenes, {} AO and {} motion-blur settings, on {}", spec.name,
               spec.scenes.size(), spec.ao.size(), spec.motionBlur.size(), session.versions.device);
  SweepOutcome outcome;
  for (const auto& name : spec.scenes) runScene(session, name, outcome);
  outcome.pareto = paretoTable(outcome.rows);
  outcome.totalSeconds = total.seconds();
  fs::create_directories(options.output);
  outcome.rows.writeCsv(options.output / "results.csv");
  outcome.rows.writeJson(options.output / "results.json");
  outcome.pareto.writeCsv(options.output / "pareto.csv");
  writeSummary(spec, outcome, session.versions, options.output / "summary.md");
  return outcome;
}

std::string formatSummaryTable(const ResultTable& rows) { return formatSummaryTableImpl(rows); }

namespace {
std::string formatSummaryTableImpl(const ResultTable& rows) {
  // "fit RMSE": after the best global gain and offset (how much of the error is calibration).
  std::string out = fmt::format("| {:<12} | {:<12} | {:<22} | {:>6} | {:>4} | {:>8} | {:>8} | {:>7} | {:>9} | {:>8} |\n",
                                "scene", "effect", "setting", "radius", "taps", "RMSE", "fit RMSE", "FLIP", "bias", "ms");
  out += "|" + std::string(14, '-') + "|" + std::string(14, '-') + "|" + std::string(24, '-') + "|" +
         std::string(8, '-') + "|" + std::string(6, '-') + "|" + std::string(10, '-') + "|" +
         std::string(10, '-') + "|" + std::string(9, '-') + "|" + std::string(11, '-') + "|" +
         std::string(10, '-') + "|\n";
  for (const auto& r : rows.rows()) {
    auto num = [&](const char* c, const char* f) {
      const auto v = r.number(c);
      return v ? fmt::format(fmt::runtime(f), *v) : std::string("-");
    };
    out += fmt::format("| {:<12} | {:<12} | {:<22} | {:>6} | {:>4} | {:>8} | {:>8} | {:>7} | {:>9} | {:>8} |\n",
                       r.text("scene"), r.text("effect"), r.text("setting"), num("radius", "{:.3g}"),
                       r.text("taps"), num("all.rmse", "{:.5f}"), num("all.affine_rmse", "{:.5f}"),
                       num("all.flip", "{:.4f}"),
                       num("all.bias", "{:+.5f}"), num("ms", "{:.2f}"));
  }
  return out;
}

}  // namespace

}  // namespace fxt
