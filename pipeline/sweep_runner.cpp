#include "pipeline/sweep_runner.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <functional>
#include <future>
#include <optional>

#include "core/error.h"
#include "core/image_io.h"
#include "core/progress.h"
#include "core/timer.h"
#include "effects/ao/ao_camera.h"
#include "groundtruth/ao_truth.h"
#include "groundtruth/gbuffer.h"
#include "groundtruth/mb_truth.h"
#include "groundtruth/ray_scene.h"
#include "pipeline/effect_rows.h"
#include "pipeline/sweep_outputs.h"

namespace fxt {

namespace fs = std::filesystem;

namespace {

// Who the row is about, as its first columns: set on fresh and stored rows alike, so a stored
// row shared by two scenes of identical content, or two labels of one setting, reads as the
// job that asked.
ResultRow withIdentity(const ResultRow& row, const SweepPlan& plan, const RowJob& job) {
  const PlannedScene& scene = plan.scenes[job.scene];
  ResultRow out;
  out.set("row_key", job.key);
  out.set("scene", scene.scene.name).set("scene_id", scene.id).set("scene_spec", scene.source);
  out.set("effect", std::string(effectKindName(job.effect)));
  out.set("tier", job.tier).set("setting", job.setting);
  for (const auto& [name, cell] : row.cells()) {
    if (!out.find(name)) out.set(name, cell);
  }
  return out;
}

class PlanRunner {
 public:
  PlanRunner(SweepSession& session, const SweepPlan& plan, SweepOutcome& outcome, const RowObserver& observer)
      : session_(session), plan_(plan), outcome_(outcome), observer_(observer),
        progress_("shade + compare", plan.rows.size()) {}

  void runScene(std::size_t sceneIndex) {
    const PlannedScene& planned = plan_.scenes[sceneIndex];
    if (!planned.skipped.empty()) {
      spdlog::info("{}: skipped: {}", planned.id, planned.skipped);
      return;
    }
    const RayScene rays(planned.scene, session_.embree);
    std::optional<Image> gbuffer;
    std::vector<MbTruth> mbTruths;
    std::vector<std::size_t> mbJobs;
    for (std::size_t t = 0; t < plan_.mbTruths.size(); ++t) {
      if (plan_.mbTruths[t].scene != sceneIndex || !truthHasRows(plan_, EffectKind::MotionBlur, t)) continue;
      mbTruths.push_back(mbTruth(rays, t));
      mbJobs.push_back(t);
      // The sharp frame is the G-buffer both effects read.
      if (!gbuffer) gbuffer = mbTruths.back().sharp;
    }
    if (!gbuffer) {
      Stopwatch watch;
      gbuffer = renderGBuffer(rays);
      outcome_.groundTruthSeconds += watch.seconds();
    }
    if (session_.options.images) {
      writeExr(*gbuffer, session_.options.output / "images" / (planned.id + ".gbuffer.exr"));
    }
    for (std::size_t t = 0; t < plan_.aoTruths.size(); ++t) {
      if (plan_.aoTruths[t].scene == sceneIndex && truthHasRows(plan_, EffectKind::Ao, t)) {
        runAoTruth(rays, *gbuffer, t);
      }
    }
    for (std::size_t i = 0; i < mbJobs.size(); ++i) runMbRows(mbTruths[i], mbJobs[i]);
  }

  void finish() {
    finishPending();
    progress_.finish();
  }

 private:
  MbTruth mbTruth(const RayScene& rays, std::size_t t) {
    const MbTruthJob& job = plan_.mbTruths[t];
    Stopwatch watch;
    MbTruth truth = computeMbTruth(rays, job.settings, &session_.cache);
    if (truth.sharpFrame) {
      spdlog::info("{}: no motion over the shutter: ground truth = sharp frame", plan_.scenes[job.scene].id);
    }
    (truth.fromCache ? outcome_.truthReused : outcome_.truthComputed) += 1;
    outcome_.groundTruthSeconds += watch.seconds();
    if (session_.options.images && !truth.sharpFrame) {
      const fs::path stem = session_.options.output / "images" / mbTruthImageStem(plan_, job);
      writeExr(truth.blurred, stem.string() + ".exr");
      writePng(truth.blurred, {mbchannel::kColor[0], mbchannel::kColor[1], mbchannel::kColor[2]}, stem.string() + ".png");
    }
    return truth;
  }

  // A finished row from the store, or `shade(beforeTiming)` run now (it returns the rest of the
  // row, which runs on another thread while the next row is built and makes its output, and is
  // waited for before that row's timed runs: nothing overlaps a timing). The observer sees each
  // row, in plan order, with the output it was made from.
  template <typename Shade>
  void addRow(const RowJob& job, const Image& truth, const Image& gbuffer, const metrics::ComparisonConfig& config,
              Shade&& shade) {
    // Two jobs may share a key (two scenes of one content, two labels of one setting): the
    // second reuses what the first stores, so that one is finished before the store is read.
    if (pending_ && pending_->job->key == job.key) finishPending();
    std::optional<ResultRow> row = session_.rows.load(job.key);
    std::optional<Image> candidate;
    if (row && observer_) {
      candidate = session_.outputs.load(job.key);
      if (!candidate) row.reset();  // a row without its image cannot be judged: make both again
    }
    if (row) {
      finishPending();
      ++outcome_.rowsReused;
      record(job, std::move(*row), candidate ? &*candidate : nullptr, truth, gbuffer, config);
      return;
    }
    RowFinish finish = shade([this] { finishPending(); });
    FXT_CHECK(!pending_);
    Pending& p = pending_.emplace(Pending{&job, &truth, &gbuffer, &config, {}, {}});
    p.done = std::async(std::launch::async, [this, &job, &p, finish = std::move(finish)] {
      ComputedRow computed = finish(p.times);
      session_.rows.store(job.key, computed.row);  // here: kept even if a later row fails
      return computed;
    });
  }

  // The row shaded last, finished: stored, seen by the observer, added.
  void finishPending() {
    if (!pending_) return;
    pending_->done.wait();  // its task writes pending_->times until then
    Pending p = std::move(*pending_);
    pending_.reset();
    ComputedRow computed = p.done.get();  // rethrows what finishing threw
    outcome_.metricSeconds += p.times.metricSeconds;
    ++outcome_.rowsComputed;
    record(*p.job, std::move(computed.row), &computed.candidate, *p.truth, *p.gbuffer, *p.config);
  }

  // On the way out of a truth's rows by an exception: the finishing thread reads that truth, so
  // it is waited for (its row is stored; what it threw is dropped for the error on its way).
  struct PendingGuard {
    explicit PendingGuard(PlanRunner& r) : runner(r) {}
    PendingGuard(const PendingGuard&) = delete;
    PendingGuard& operator=(const PendingGuard&) = delete;
    ~PendingGuard() {
      if (runner.pending_) runner.pending_->done.wait();
    }
    PlanRunner& runner;
  };

  // `candidate`: the row's output; a stored row's is loaded only for an observer.
  void record(const RowJob& job, ResultRow row, const Image* candidate, const Image& truth, const Image& gbuffer,
              const metrics::ComparisonConfig& config) {
    ResultRow out = withIdentity(row, plan_, job);
    if (observer_) {
      FXT_CHECK(candidate != nullptr);
      observer_(RowContext{plan_, job, out, *candidate, truth, gbuffer, config});
    }
    outcome_.rows.add(std::move(out));
    progress_.advance();
  }

  void runAoTruth(const RayScene& rays, const Image& gbuffer, std::size_t t) {
    const AoTruthJob& job = plan_.aoTruths[t];
    const Scene& scene = plan_.scenes[job.scene].scene;
    Stopwatch watch;
    const AoTruth truth = computeAoTruth(rays, job.settings, AoReference::RayTraced, &session_.cache, &gbuffer);
    std::optional<AoTruth> heightField;
    if (!job.heightFieldKeys.empty()) {
      heightField = computeAoTruth(rays, job.settings, AoReference::HeightField, &session_.cache, &gbuffer);
    }
    (truth.fromCache ? outcome_.truthReused : outcome_.truthComputed) += 1;
    if (heightField) (heightField->fromCache ? outcome_.truthReused : outcome_.truthComputed) += 1;
    outcome_.groundTruthSeconds += watch.seconds();
    if (session_.options.images) {
      for (std::size_t j = 0; j < job.settings.radii.size(); ++j) {
        const fs::path stem = session_.options.output / "images" / aoTruthImageStem(plan_, job, j);
        writeExr(truth.result.images[j], stem.string() + ".exr");
        writePng(truth.result.images[j], {aochannel::kVisibility}, stem.string() + ".png");
        if (heightField) {
          writeExr(heightField->result.images[j], stem.string() + ".heightfield.exr");
          writePng(heightField->result.images[j], {aochannel::kVisibility}, stem.string() + ".heightfield.png");
        }
      }
    }
    const AoCamera camera = aoCamera(scene.worldTransform(scene.camera.node, scene.shutter.center),
                                     scene.camera.fovYDegrees, scene.camera.nearPlane, scene.camera.farPlane);
    std::optional<AoEffectInputs> inputs;
    const metrics::ComparisonConfig config = aoComparisonConfig(gbuffer, job.settings.replicates, false);
    const PendingGuard guard(*this);
    for (const RowJob& row : plan_.rows) {
      if (row.effect != EffectKind::Ao || row.truth != t) continue;
      addRow(row, truth.result.images[row.radiusIndex], gbuffer, config, [&](const std::function<void()>& beforeTiming) {
        if (!inputs) inputs = aoEffectInputs(gbuffer, camera);
        const std::size_t j = row.radiusIndex;
        const AoRowTruth rowTruth{gbuffer, truth.result.images[j],
                                  heightField ? &heightField->result.images[j] : nullptr, job};
        RowTimes times;
        RowFinish finish = shadeAoRow(session_, plan_, row, rowTruth, *inputs, times, beforeTiming);
        outcome_.shaderSeconds += times.shaderSeconds;
        const bool fromCache = truth.fromCache;
        const double seconds = fromCache ? std::numeric_limits<double>::quiet_NaN() : truth.result.stats.seconds;
        return RowFinish([finish = std::move(finish), fromCache, seconds](RowTimes& finishing) {
          ComputedRow r = finish(finishing);
          r.row.set("gt.from_cache", fromCache);
          r.row.set("gt.seconds", seconds);
          return r;
        });
      });
    }
    finishPending();  // before the truth, heightField and inputs it reads go
  }

  void runMbRows(const MbTruth& truth, std::size_t t) {
    const MbTruthJob& job = plan_.mbTruths[t];
    std::optional<MotionBlurInputs> inputs;
    const metrics::ComparisonConfig config =
        motionBlurComparisonConfig(truth.sharp, truth.sharpFrame, job.settings.replicates, false);
    const PendingGuard guard(*this);
    for (const RowJob& row : plan_.rows) {
      if (row.effect != EffectKind::MotionBlur || row.truth != t) continue;
      addRow(row, truth.blurred, truth.sharp, config, [&](const std::function<void()>& beforeTiming) {
        if (!inputs) inputs = motionBlurInputs(truth.sharp);
        RowTimes times;
        RowFinish finish = shadeMotionBlurRow(session_, plan_, row, truth, job, *inputs, times, beforeTiming);
        outcome_.shaderSeconds += times.shaderSeconds;
        const bool fromCache = truth.fromCache;
        const double seconds =
            fromCache || truth.sharpFrame ? std::numeric_limits<double>::quiet_NaN() : truth.stats.seconds;
        return RowFinish([finish = std::move(finish), fromCache, seconds](RowTimes& finishing) {
          ComputedRow r = finish(finishing);
          r.row.set("gt.from_cache", fromCache);
          r.row.set("gt.seconds", seconds);
          return r;
        });
      });
    }
    finishPending();  // before the truth and inputs it reads go
  }

  SweepSession& session_;
  const SweepPlan& plan_;
  SweepOutcome& outcome_;
  const RowObserver& observer_;
  Progress progress_;
  // The row being finished on its own thread; its pointers are into the plan and the scene's
  // truths, which outlive it (finishPending() runs at the end of each truth's rows).
  struct Pending {
    const RowJob* job;
    const Image* truth;
    const Image* gbuffer;
    const metrics::ComparisonConfig* config;
    RowTimes times;
    std::future<ComputedRow> done;
  };
  std::optional<Pending> pending_;
};

// The rows in the order a run adds them: per scene, the AO truths' rows, then motion blur's.
std::vector<const RowJob*> rowsInRunOrder(const SweepPlan& plan) {
  std::vector<const RowJob*> order;
  for (std::size_t i = 0; i < plan.scenes.size(); ++i) {
    if (!plan.scenes[i].skipped.empty()) continue;
    for (const EffectKind effect : {EffectKind::Ao, EffectKind::MotionBlur}) {
      const std::size_t truths = effect == EffectKind::Ao ? plan.aoTruths.size() : plan.mbTruths.size();
      for (std::size_t t = 0; t < truths; ++t) {
        const std::size_t scene = effect == EffectKind::Ao ? plan.aoTruths[t].scene : plan.mbTruths[t].scene;
        if (scene != i) continue;
        for (const RowJob& row : plan.rows) {
          if (row.effect == effect && row.truth == t) order.push_back(&row);
        }
      }
    }
  }
  return order;
}

// --assemble: the tables of a plan whose rows other processes (shards) put in the store.
void assembleFromStore(const SweepSession& session, const SweepSpec& spec, const SweepPlan& plan, SweepOutcome& outcome) {
  std::size_t missing = 0;
  std::string first;
  const std::vector<const RowJob*> order = rowsInRunOrder(plan);
  for (const RowJob* job : order) {
    std::optional<ResultRow> row = session.rows.load(job->key);
    if (!row) {
      if (missing++ == 0) {
        first = fmt::format("{} {} '{}'", plan.scenes[job->scene].id, effectKindName(job->effect), job->setting);
      }
      continue;
    }
    outcome.rows.add(withIdentity(*row, plan, *job));
    ++outcome.rowsReused;
  }
  if (missing > 0) {
    throw makeError("sweep '{}' --assemble: {} of {} rows are not in the store {} (the first: {}): run the "
                    "shards that make them (fxtruth sweep SPEC --shard I/N --cache {}), or drop --assemble to "
                    "compute them here",
                    spec.name, missing, order.size(), (session.options.cache / "rows").string(), first,
                    session.options.cache.string());
  }
}

SweepPlan planOf(const SweepSpec& spec, const RunOptions& options, const SweepSession& session,
                 SweepPlan* unsharded = nullptr) {
  SweepPlan plan = buildPlan(spec, session.versions, options.scenes);
  applyFilter(plan, options.filter);
  if (unsharded) *unsharded = plan;
  if (options.shard) {
    const ShardPartition partition = partitionPlan(plan, options.shard->count);
    keepShard(plan, partition, options.shard->index);
  }
  return plan;
}

}  // namespace

std::vector<PlanStep> planSweep(const SweepSpec& spec, const RunOptions& options, SweepPlan* planOut) {
  SweepSession session(options);  // the row keys name the device and the shaders' hash
  const SweepPlan plan = planOf(spec, options, session, planOut);
  return describePlan(plan, session.cache, session.rows);
}

SweepOutcome runSweep(const SweepSpec& spec, const RunOptions& options, const RowObserver& observer) {
  const auto started = std::chrono::system_clock::now();
  Stopwatch total;
  FXT_CHECK_MSG(!(options.assemble && observer), "an observer needs the rows' images: it cannot assemble");
  SweepSession session(options);
  SweepPlan plan = planOf(spec, options, session);
  if (plan.rows.empty() && options.shard) {
    spdlog::info("sweep '{}': shard {}/{} has no rows (fewer truth groups than shards)", spec.name,
                 options.shard->index, options.shard->count);
    SweepOutcome none;
    none.versions = session.versions;
    return none;
  }
  if (plan.rows.empty()) {
    throw makeError("sweep '{}': the plan has no rows: no scene asks for an effect the spec has "
                    "settings for{} (fxtruth scenes lists what each scene asks for)",
                    spec.name, options.filter.empty() ? "" : ", or --filter " + options.filter.describe() + " matches none");
  }
  spdlog::info("sweep '{}': {} scenes, {} rows ({} AO, {} motion-blur truths), on {}", spec.name,
               plan.scenes.size(), plan.rows.size(), plan.aoTruths.size(), plan.mbTruths.size(),
               session.versions.device);
  for (const auto& s : plan.scenes) {
    for (const auto& note : s.scene.notes) spdlog::info("{}: {}", s.id, note);
  }
  SweepOutcome outcome;
  outcome.versions = session.versions;
  if (options.assemble) {
    assembleFromStore(session, spec, plan, outcome);
  } else {
    PlanRunner runner(session, plan, outcome, observer);
    for (std::size_t i = 0; i < plan.scenes.size(); ++i) runner.runScene(i);
    runner.finish();
  }
  outcome.pareto = paretoTable(outcome.rows);
  outcome.totalSeconds = total.seconds();
  RunRecord record;
  record.spec = &spec;
  record.options = &options;
  record.plan = &plan;
  record.versions = session.versions;
  record.started = started;
  record.finished = std::chrono::system_clock::now();
  writeSweepOutputs(record, outcome);
  return outcome;
}

}  // namespace fxt
