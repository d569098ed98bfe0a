#include "pipeline/sweep_plan.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>

#include "core/content_hash.h"
#include "core/error.h"
#include "core/file_name.h"
#include "groundtruth/ao_truth.h"
#include "groundtruth/mb_truth.h"
#include "pipeline/ao_knobs.h"
#include "pipeline/mb_knobs.h"
#include "pipeline/row_keys.h"
#include "scenes/scene_hash.h"
#include "scenes/scene_library.h"
#include "scenes/stress_scene.h"

namespace fxt {

namespace fs = std::filesystem;

const char* effectKindName(EffectKind kind) { return kind == EffectKind::Ao ? "ao" : "motion_blur"; }

namespace {

// Unique ids: a name that two scenes share gets a hash of where each came from.
void assignIds(std::vector<PlannedScene>& scenes) {
  std::map<std::string, int> uses;
  for (const auto& s : scenes) ++uses[safeFileStem(s.scene.name)];
  std::map<std::string, std::string> seen;  // id -> source
  for (auto& s : scenes) {
    std::string id = safeFileStem(s.scene.name);
    if (uses[id] > 1) {
      std::error_code ec;
      const fs::path where = s.scene.source.empty() ? fs::path(s.source) : fs::weakly_canonical(s.scene.source, ec);
      id += "-" + ContentHash().text(where.string()).hex().substr(0, 8);
    }
    if (const auto it = seen.find(id); it != seen.end()) {
      throw makeError("scenes: '{}' is listed twice (as '{}' and '{}')", s.scene.name, it->second, s.source);
    }
    seen.emplace(id, s.source);
    s.id = std::move(id);
  }
}

PlannedScene planScene(const std::string& source, const SweepSpec& spec, const SceneLoadOptions& options) {
  PlannedScene p;
  p.source = source;
  if (isStressSceneName(source)) {
    // Built at the spec's resolution (unless its name gives one): its speeds are in pixels.
    p.scene = stressScene(source, spec.resolution);
  } else {
    p.scene = loadScene(source, options);
    if (spec.resolution) p.scene.resolution = *spec.resolution;
  }
  // Every motion-blur budget shares the exposure (sweep_spec.cpp): the first one's shutter.
  p.scene = withMbShutter(std::move(p.scene), spec.mbTruths.front());
  p.ao = p.scene.effects.ambientOcclusion && !spec.ao.empty();
  p.motionBlur = p.scene.effects.motionBlur && !spec.motionBlur.empty();
  if (!p.ao && !p.motionBlur) {
    p.skipped = fmt::format("asks for{}{}, which this sweep has no settings for",
                            p.scene.effects.ambientOcclusion ? " ao" : "",
                            p.scene.effects.motionBlur ? " motion_blur" : "");
  }
  return p;
}

void planAo(SweepPlan& plan, std::size_t sceneIndex, const std::string& sceneHash, const SweepSpec& spec,
            const Versions& versions) {
  const Scene& scene = plan.scenes[sceneIndex].scene;
  struct Run {
    AoEffectSettings settings;
    std::string tier;
    std::string label;
  };
  std::vector<Run> runs;
  for (std::size_t i = 0; i < spec.ao.size(); ++i) {
    const std::string where = fmt::format("ao[{}]", i);
    const nlohmann::json* r = spec.ao[i].knob("radius");
    // A setting without a radius runs at each of the scene's own radii.
    const std::vector<double> radii = r && r->is_number() ? std::vector<double>{r->get<double>()} : scene.effects.aoRadii;
    for (double radius : radii) {
      AoEffectSettings s = aoSettingsFrom(spec.ao[i], radius, where);
      const nlohmann::json* tier = spec.ao[i].knob("tier");
      std::string label = s.name;
      runs.push_back({std::move(s), tier ? tier->get<std::string>() : "current-gen", std::move(label)});
    }
  }
  std::vector<double> radii;
  for (const auto& run : runs) radii.push_back(run.settings.radius);
  std::sort(radii.begin(), radii.end());
  radii.erase(std::unique(radii.begin(), radii.end()), radii.end());

  for (std::size_t b = 0; b < spec.aoTruths.size(); ++b) {
    AoTruthJob truth;
    truth.scene = sceneIndex;
    truth.budget = b;
    truth.settings = spec.aoTruths[b];
    truth.settings.radii = radii;
    for (std::size_t j = 0; j < radii.size(); ++j) {
      truth.keys.push_back(aoTruthKeyOf(sceneHash, truth.settings, j, AoReference::RayTraced));
      if (spec.heightField) {
        truth.heightFieldKeys.push_back(aoTruthKeyOf(sceneHash, truth.settings, j, AoReference::HeightField));
      }
    }
    const std::size_t truthIndex = plan.aoTruths.size();
    for (const auto& run : runs) {
      RowJob row;
      row.effect = EffectKind::Ao;
      row.scene = sceneIndex;
      row.truth = truthIndex;
      row.radiusIndex = static_cast<std::size_t>(
          std::lower_bound(radii.begin(), radii.end(), run.settings.radius) - radii.begin());
      row.tier = run.tier;
      row.setting = run.label;
      row.ao = run.settings;
      row.key = aoRowKey(truth.keys[row.radiusIndex],
                         spec.heightField ? truth.heightFieldKeys[row.radiusIndex] : std::string(),
                         run.settings, plan.timingRepeats, versions);
      plan.rows.push_back(std::move(row));
    }
    plan.aoTruths.push_back(std::move(truth));
  }
}

void planMotionBlur(SweepPlan& plan, std::size_t sceneIndex, const std::string& sceneHash, const SweepSpec& spec,
                    const Versions& versions) {
  const Scene& scene = plan.scenes[sceneIndex].scene;
  std::vector<MotionBlurSettings> settings;
  for (std::size_t i = 0; i < spec.motionBlur.size(); ++i) {
    settings.push_back(motionBlurSettingsFrom(spec.motionBlur[i], fmt::format("motion_blur[{}]", i)));
  }
  const bool sharp = mbTruthIsSharpFrame(scene);
  for (std::size_t b = 0; b < spec.mbTruths.size(); ++b) {
    MbTruthJob truth;
    truth.scene = sceneIndex;
    truth.budget = b;
    truth.settings = spec.mbTruths[b];
    truth.sharpFrame = sharp;
    truth.key = sharp ? "sharp:" + sceneHash : mbTruthKeyOf(sceneHash, truth.settings);
    const std::size_t truthIndex = plan.mbTruths.size();
    for (std::size_t i = 0; i < settings.size(); ++i) {
      RowJob row;
      row.effect = EffectKind::MotionBlur;
      row.scene = sceneIndex;
      row.truth = truthIndex;
      const nlohmann::json* tier = spec.motionBlur[i].knob("tier");
      row.tier = tier ? tier->get<std::string>() : "current-gen";
      row.setting = settings[i].name;
      row.motionBlur = settings[i];
      row.key = motionBlurRowKey(truth.key, settings[i], plan.timingRepeats, versions);
      plan.rows.push_back(std::move(row));
    }
    plan.mbTruths.push_back(std::move(truth));
    if (sharp) break;  // every budget of a sharp-frame truth is the same truth
  }
}

}  // namespace

SweepPlan buildPlan(const SweepSpec& spec, const Versions& versions, const SceneLoadOptions& sceneOptions) {
  FXT_CHECK(!spec.aoTruths.empty() && !spec.mbTruths.empty());
  SweepPlan plan;
  plan.timingRepeats = spec.timingRepeats;
  plan.aoBudgets = spec.aoTruths.size();
  plan.mbBudgets = spec.mbTruths.size();
  for (const auto& source : spec.scenes) plan.scenes.push_back(planScene(source, spec, sceneOptions));
  assignIds(plan.scenes);
  for (std::size_t i = 0; i < plan.scenes.size(); ++i) {
    if (!plan.scenes[i].ao && !plan.scenes[i].motionBlur) continue;
    // Once per scene: it reads every vertex and texel.
    const std::string sceneHash = sceneContentHash(plan.scenes[i].scene);
    if (plan.scenes[i].ao) planAo(plan, i, sceneHash, spec, versions);
    if (plan.scenes[i].motionBlur) planMotionBlur(plan, i, sceneHash, spec, versions);
  }
  return plan;
}

void applyFilter(SweepPlan& plan, const PlanFilter& filter) {
  if (filter.empty()) return;
  std::vector<RowJob> kept;
  for (auto& row : plan.rows) {
    const PlannedScene& s = plan.scenes[row.scene];
    if (filter.matches(s.id, s.scene.name, effectKindName(row.effect), row.setting)) kept.push_back(std::move(row));
  }
  plan.rows = std::move(kept);
  for (std::size_t i = 0; i < plan.scenes.size(); ++i) {
    const bool any = std::any_of(plan.rows.begin(), plan.rows.end(), [&](const RowJob& r) { return r.scene == i; });
    if (!any && plan.scenes[i].skipped.empty()) plan.scenes[i].skipped = "no row matches --filter " + filter.describe();
  }
}

bool truthHasRows(const SweepPlan& plan, EffectKind effect, std::size_t truth) {
  return std::any_of(plan.rows.begin(), plan.rows.end(),
                     [&](const RowJob& r) { return r.effect == effect && r.truth == truth; });
}

std::string rowImageStem(const SweepPlan& plan, const RowJob& row) {
  const std::string& scene = plan.scenes[row.scene].id;
  const std::string radius = row.ao ? fmt::format(".r{}", row.ao->radius) : "";
  return fmt::format("{}.{}{}.{}.{}", scene, effectKindName(row.effect), radius, safeFileStem(row.setting),
                     row.key.substr(0, 8));
}

std::string aoTruthImageStem(const SweepPlan& plan, const AoTruthJob& truth, std::size_t radiusIndex) {
  return fmt::format("{}.truth.ao.r{}.{}", plan.scenes[truth.scene].id, truth.settings.radii[radiusIndex],
                     truth.keys[radiusIndex].substr(0, 8));
}

std::string mbTruthImageStem(const SweepPlan& plan, const MbTruthJob& truth) {
  return fmt::format("{}.truth.mb.{}", plan.scenes[truth.scene].id,
                     safeFileStem(truth.key).substr(0, 14));
}

std::vector<PlanStep> describePlan(const SweepPlan& plan, const GroundTruthCache& cache, const RowStore& rows) {
  std::vector<PlanStep> steps;
  for (std::size_t i = 0; i < plan.scenes.size(); ++i) {
    const PlannedScene& s = plan.scenes[i];
    for (const auto& note : s.scene.notes) steps.push_back({s.id, "note", note});
    if (!s.skipped.empty()) {
      steps.push_back({s.id, "-", "skipped: " + s.skipped});
      continue;
    }
    steps.push_back({s.id, "gbuffer", "to run (one ray per pixel)"});
    for (std::size_t ti = 0; ti < plan.aoTruths.size(); ++ti) {
      const AoTruthJob& t = plan.aoTruths[ti];
      if (t.scene != i || !truthHasRows(plan, EffectKind::Ao, ti)) continue;
      std::string radii;
      for (double r : t.settings.radii) radii += (radii.empty() ? "" : ",") + fmt::format("{}", r);
      const auto allCached = [&](const std::vector<std::string>& keys) {
        return std::all_of(keys.begin(), keys.end(), [&](const std::string& k) { return cache.contains(k); });
      };
      const std::string budget = plan.aoBudgets > 1 ? fmt::format(" budget {}", t.budget) : "";
      steps.push_back({s.id, "truth ao r=" + radii + budget, allCached(t.keys) ? "cached" : "to run"});
      if (!t.heightFieldKeys.empty()) {
        steps.push_back({s.id, "truth ao-heightfield r=" + radii + budget,
                         allCached(t.heightFieldKeys) ? "cached" : "to run"});
      }
    }
    for (std::size_t ti = 0; ti < plan.mbTruths.size(); ++ti) {
      const MbTruthJob& t = plan.mbTruths[ti];
      if (t.scene != i || !truthHasRows(plan, EffectKind::MotionBlur, ti)) continue;
      const std::string budget = plan.mbBudgets > 1 && !t.sharpFrame ? fmt::format(" budget {}", t.budget) : "";
      steps.push_back({s.id, "truth mb" + budget,
                       t.sharpFrame ? "skipped: no motion over the shutter, truth = sharp frame"
                                    : cache.contains(t.key) ? "cached" : "to run"});
    }
    for (const auto& r : plan.rows) {
      if (r.scene != i) continue;
      const bool ao = r.effect == EffectKind::Ao;
      const std::size_t budget = ao ? plan.aoTruths[r.truth].budget : plan.mbTruths[r.truth].budget;
      const bool budgets = ao ? plan.aoBudgets > 1 : plan.mbBudgets > 1 && !plan.mbTruths[r.truth].sharpFrame;
      std::string job = ao ? fmt::format("shade+compare ao {} r={}", r.setting, r.ao->radius)
                           : fmt::format("shade+compare motion_blur {}", r.setting);
      if (budgets) job += fmt::format(" budget {}", budget);
      steps.push_back({s.id, job, rows.contains(r.key) ? "stored" : "to run"});
    }
  }
  return steps;
}

}  // namespace fxt
