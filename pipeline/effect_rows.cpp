#include "pipeline/effect_rows.h"

#include <fmt/format.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <cmath>

#include "core/image_io.h"
#include "core/timer.h"
#include "effects/ao/ao_effect.h"
#include "effects/ao/ao_knob_table.h"
#include "effects/motionblur/motion_blur_effect.h"
#include "effects/motionblur/motion_blur_knob_table.h"
#include "effects/motionblur/motion_blur_params.h"
#include "groundtruth/ao_integrator.h"
#include "groundtruth/gbuffer.h"
#include "metrics/ao_decomposition.h"
#include "pipeline/heatmap_png.h"
#include "pipeline/pass_timing.h"
#include "pipeline/row_columns.h"
#include "pipeline/stability_columns.h"

namespace fxt {

namespace fs = std::filesystem;

// "moving" is where the sharp frame moves by more than half a pixel, grown by the largest blur
// radius: the blur smears over the still background there, and that halo is where a
// reconstruction filter errs most.
std::vector<metrics::Mask> imageMasks(const Image& gbuffer) {
  const int w = gbuffer.width(), h = gbuffer.height();
  std::vector<metrics::Mask> masks;
  masks.emplace_back("all", w, h, true);
  masks.push_back(metrics::edgeMask(gbuffer, gbuffer::kDepth));
  metrics::Mask moving = metrics::movingMask(gbuffer, {gbuffer::kVelocity[0], gbuffer::kVelocity[1]});
  double reach = 0.0;
  auto vx = gbuffer.channel(gbuffer::kVelocity[0]);
  auto vy = gbuffer.channel(gbuffer::kVelocity[1]);
  for (std::size_t i = 0; i < vx.size(); ++i) {
    const double speed = std::hypot(double(vx[i]), double(vy[i]));
    if (std::isfinite(speed)) reach = std::max(reach, speed);
  }
  moving = metrics::dilate(moving, static_cast<int>(std::min(64.0, std::ceil(reach))));
  moving.rename("moving");
  masks.push_back(moving);
  masks.push_back(metrics::subtract(masks.front(), moving, "static"));
  return masks;
}

metrics::ComparisonConfig aoComparisonConfig(const Image& gbuffer, int replicates, bool errorMaps) {
  metrics::ComparisonConfig config;
  config.referenceChannels = {aochannel::kVisibility};
  config.candidateChannels = {aochannels::kVisibility};
  config.referenceStderrChannels = {aochannel::kStderr};
  config.masks = imageMasks(gbuffer);  // intersected with the truth's valid pixels: sky is out
  config.errorMaps = errorMaps;
  config.noiseAware.stderrDegreesOfFreedom = replicates - 1;
  return config;
}

metrics::ComparisonConfig motionBlurComparisonConfig(const Image& sharp, bool sharpFrame, int replicates,
                                                     bool errorMaps) {
  metrics::ComparisonConfig config;
  config.referenceChannels = {mbchannel::kColor[0], mbchannel::kColor[1], mbchannel::kColor[2]};
  config.candidateChannels = {mbchannels::kColor[0], mbchannels::kColor[1], mbchannels::kColor[2]};
  config.referenceStderrChannels = {mbchannel::kStderrChannel[0], mbchannel::kStderrChannel[1],
                                    mbchannel::kStderrChannel[2]};
  config.masks = imageMasks(sharp);
  config.errorMaps = errorMaps;
  // The truth's per-pixel errors come from its replicates; the sharp frame has none.
  if (!sharpFrame) config.noiseAware.stderrDegreesOfFreedom = replicates - 1;
  return config;
}

namespace {

// The row's output as EXR and as a PNG preview as the effect shows it.
void writeOutputImages(const SweepSession& session, const SweepPlan& plan, const RowJob& row, const Image& candidate,
                       const std::vector<std::string>& shown) {
  if (!session.options.images) return;
  const fs::path stem = session.options.output / "images" / rowImageStem(plan, row);
  writeExr(candidate, stem.string() + ".exr");
  writePng(candidate, shown, stem.string() + ".png");
}

// The row's error maps as EXR, its header naming the row (scene, setting, truth, versions), and
// |error| as a magma heatmap PNG (pipeline/heatmap_png.h).
void writeErrorImages(const SweepSession& session, const SweepPlan& plan, const RowJob& row,
                      const metrics::ComparisonResult& result, const std::string& truthKey) {
  if (!session.options.images || !result.errorMaps) return;
  const fs::path stem = session.options.output / "images" / rowImageStem(plan, row);
  Image errors = *result.errorMaps;
  auto& meta = errors.metadata();
  const PlannedScene& scene = plan.scenes[row.scene];
  meta["scene"] = scene.scene.name;
  meta["scene_id"] = scene.id;
  meta["effect"] = effectKindName(row.effect);
  meta["setting"] = row.setting;
  meta["row_key"] = row.key;
  meta["truth_key"] = truthKey;
  meta["version.fxtruth"] = session.versions.fxtruth;
  meta["version.embree"] = session.versions.embree;
  meta["version.glslang"] = session.versions.glslang;
  meta["version.device"] = session.versions.device;
  meta["version.shaders"] = session.versions.shadersHash;
  writeExr(errors, stem.string() + ".error.exr");
  // |error| over [0, its 99th percentile], so one hot pixel does not flatten the rest.
  const auto abs = errors.channel(metrics::errormap::kAbs);
  std::vector<float> finite;
  for (const float v : abs) {
    if (std::isfinite(v)) finite.push_back(v);
  }
  double top = 0.0;
  if (!finite.empty()) {
    const auto k = static_cast<std::ptrdiff_t>(0.99 * static_cast<double>(finite.size() - 1));
    std::nth_element(finite.begin(), finite.begin() + k, finite.end());
    top = finite[static_cast<std::size_t>(k)];
  }
  writeHeatmapPng(abs, errors.width(), errors.height(), top, "|error| (clipped at its 99th percentile; grey: masked)",
                  stem.string() + ".error.png");
}

// The effect built, its output run, `beforeTiming()`, then the timed runs; the shading's wall
// time less that call goes to `times`.
template <typename Effect, typename Settings, typename Inputs, typename ImageOf>
auto shadeTimed(SweepSession& session, const SweepPlan& plan, const Settings& settings, const Inputs& inputs,
                ImageOf&& imageOf, RowTimes& times, const std::function<void()>& beforeTiming) {
  Stopwatch shaderWatch;
  double waited = 0.0;
  const Effect effect(*session.vulkan, *session.compiler, settings);
  using Run = decltype(effect.run(inputs));
  auto timed = std::make_shared<TimedRun<Run>>(timedRuns(
      plan.timingRepeats, [&](bool timesOnly) { return effect.run(inputs, {.timesOnly = timesOnly}); },
      [&] {
        Stopwatch wait;
        beforeTiming();
        waited = wait.seconds();
      }));
  Image candidate = imageOf(effect, timed->run);
  times.shaderSeconds += shaderWatch.seconds() - waited;
  return std::pair{std::move(timed), std::move(candidate)};
}

ComputedRow finishAoRow(SweepSession& session, const SweepPlan& plan, const RowJob& job, const AoRowTruth& truth,
                        const AoEffectInputs& inputs, const TimedRun<AoEffectRun>& timed, const Image& candidate,
                        RowTimes& times) {
  const AoEffectSettings& settings = *job.ao;
  // Nothing is timed past here: the twin, the stored output and the comparison (then the
  // images it feeds) do not depend on each other, so they run side by side.
  ResultRow stability;
  tbb::task_group beside;
  beside.run([&] { addAoStabilityColumns(stability, inputs, settings, timed.run); });
  beside.run([&] {
    session.outputs.store(job.key, candidate);
    writeOutputImages(session, plan, job, candidate, {aochannels::kVisibility});
  });
  Stopwatch metricWatch;
  const metrics::ComparisonConfig config =
      aoComparisonConfig(truth.gbuffer, truth.job.settings.replicates, session.options.images);
  const metrics::ComparisonResult result = metrics::compare(truth.truth, candidate, config);
  std::optional<metrics::AoDecomposition> parts;
  if (truth.heightField) {
    const metrics::Mask both = metrics::intersect(metrics::validMask(truth.truth, {aochannel::kVisibility}),
                                                  metrics::validMask(*truth.heightField, {aochannel::kVisibility}),
                                                  "valid");
    if (both.count() > 0) {
      parts = metrics::decomposeAoError(metrics::channelSet(truth.truth, {aochannel::kVisibility}),
                                        metrics::channelSet(*truth.heightField, {aochannel::kVisibility}),
                                        metrics::channelSet(candidate, {aochannels::kVisibility}), both);
    }
  }
  times.metricSeconds += metricWatch.seconds();
  writeErrorImages(session, plan, job, result, truth.job.keys[job.radiusIndex]);
  beside.wait();

  ResultRow row;
  const Scene& scene = plan.scenes[job.scene].scene;
  row.set("width", std::int64_t{scene.resolution.x}).set("height", std::int64_t{scene.resolution.y});
  addKnobColumns(row, aoKnobTable(), settings);
  addComparisonColumns(row, result);
  if (parts) {
    row.set("screen_limit.rmse", parts->screenLimit.rmse).set("screen_limit.bias", parts->screenLimit.bias);
    row.set("shader_vs_heightfield.rmse", parts->shaderError.rmse)
        .set("shader_vs_heightfield.bias", parts->shaderError.bias);
    row.set("decomposition.cross", parts->crossTerm);
  }
  addTimingColumns(row, timed.run.passTimes, timed.total, timed.repeats);
  row.set("taps_x_pixels", static_cast<double>(settings.taps) * inputs.width() * inputs.height());
  row.set("input_replaced", timed.run.health.clean() ? std::string("none") : timed.run.health.describe());
  row.set("gt.kind", std::string("ray-traced"));
  row.set("gt.key", truth.job.keys[job.radiusIndex]);
  row.set("gt.heightfield_key", truth.heightField ? truth.job.heightFieldKeys[job.radiusIndex] : std::string("none"));
  row.set("gt.budget", static_cast<std::int64_t>(truth.job.budget));
  addAoTruthSettingColumns(row, truth.job.settings);
  addTruthImageColumns(row, truth.truth, aochannel::kStderr, aochannel::kSamples);
  for (const auto& [name, cell] : stability.cells()) row.set(name, cell);
  addTruthHealthColumns(row, truth.truth, {aochannel::kVisibility}, {aochannel::kStderr}, aochannel::kSamples);
  session.versions.addTo(row);
  return {std::move(row), candidate};
}

ComputedRow finishMotionBlurRow(SweepSession& session, const SweepPlan& plan, const RowJob& job, const MbTruth& truth,
                                const MbTruthJob& truthJob, const MotionBlurInputs& inputs,
                                const TimedRun<MotionBlurRun>& timed, const Image& candidate, RowTimes& times) {
  const MotionBlurSettings& settings = *job.motionBlur;
  // As for AO: what follows the timed runs runs side by side.
  ResultRow stability;
  tbb::task_group beside;
  beside.run([&] { addMotionBlurStabilityColumns(stability, inputs, timed.run); });
  beside.run([&] {
    session.outputs.store(job.key, candidate);
    writeOutputImages(session, plan, job, candidate, {mbchannels::kColor[0], mbchannels::kColor[1], mbchannels::kColor[2]});
  });
  Stopwatch metricWatch;
  const metrics::ComparisonConfig config = motionBlurComparisonConfig(
      truth.sharp, truth.sharpFrame, truthJob.settings.replicates, session.options.images);
  const metrics::ComparisonResult result = metrics::compare(truth.blurred, candidate, config);
  times.metricSeconds += metricWatch.seconds();
  writeErrorImages(session, plan, job, result, truthJob.key);
  beside.wait();

  const Scene& scene = plan.scenes[job.scene].scene;
  const MotionBlurParams params = resolveMotionBlur(settings, inputs.width(), inputs.height());
  ResultRow row;
  row.set("width", std::int64_t{scene.resolution.x}).set("height", std::int64_t{scene.resolution.y});
  addKnobColumns(row, motionBlurKnobTable(), settings);
  row.set("max_radius_px", settings.maxRadius.pixels(inputs.height()));
  row.set("tile_size_px", std::int64_t{params.constants.tileSize});
  addComparisonColumns(row, result);
  addTimingColumns(row, timed.run.passTimes, timed.total, timed.repeats);
  row.set("taps_x_pixels", static_cast<double>(settings.taps) * inputs.width() * inputs.height());
  row.set("input_replaced", timed.run.health.clean() ? std::string("none") : timed.run.health.describe());
  row.set("gt.kind", std::string(truth.sharpFrame ? "sharp-frame" : "ray-traced"));
  row.set("gt.key", truthJob.key);
  row.set("gt.budget", static_cast<std::int64_t>(truthJob.budget));
  addMbTruthSettingColumns(row, truthJob.settings, scene.shutter.exposure);
  addTruthImageColumns(row, truth.blurred, mbchannel::kStderr, mbchannel::kSamples);
  for (const auto& [name, cell] : stability.cells()) row.set(name, cell);
  addTruthHealthColumns(row, truth.blurred, {mbchannel::kColor[0], mbchannel::kColor[1], mbchannel::kColor[2]},
                        {mbchannel::kStderrChannel[0], mbchannel::kStderrChannel[1], mbchannel::kStderrChannel[2]},
                        mbchannel::kSamples);
  session.versions.addTo(row);
  return {std::move(row), candidate};
}

}  // namespace

RowFinish shadeAoRow(SweepSession& session, const SweepPlan& plan, const RowJob& job, const AoRowTruth& truth,
                     const AoEffectInputs& inputs, RowTimes& times, const std::function<void()>& beforeTiming) {
  auto [shaded, candidate] = shadeTimed<AoEffect>(session, plan, *job.ao, inputs, aoEffectImage, times, beforeTiming);
  return [&session, &plan, &job, truth, &inputs, shaded, candidate = std::move(candidate)](RowTimes& finishing) {
    return finishAoRow(session, plan, job, truth, inputs, *shaded, candidate, finishing);
  };
}

RowFinish shadeMotionBlurRow(SweepSession& session, const SweepPlan& plan, const RowJob& job, const MbTruth& truth,
                             const MbTruthJob& truthJob, const MotionBlurInputs& inputs, RowTimes& times,
                             const std::function<void()>& beforeTiming) {
  auto [shaded, candidate] =
      shadeTimed<MotionBlurEffect>(session, plan, *job.motionBlur, inputs, motionBlurImage, times, beforeTiming);
  return [&session, &plan, &job, &truth, &truthJob, &inputs, shaded, candidate = std::move(candidate)](
             RowTimes& finishing) {
    return finishMotionBlurRow(session, plan, job, truth, truthJob, inputs, *shaded, candidate, finishing);
  };
}

}  // namespace fxt
