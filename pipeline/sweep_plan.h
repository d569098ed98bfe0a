// A sweep as data: every scene (loaded, with a unique file-safe id), every ground-truth job and
// every row job (a shader setting against one truth) with its exact store key, built once and
// used by --dry-run, the run, and whatever reads a plan (gate, report, shards).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "effects/ao/ao_settings.h"
#include "effects/motionblur/motion_blur_settings.h"
#include "groundtruth/ao_settings.h"
#include "groundtruth/gt_cache.h"
#include "groundtruth/mb_settings.h"
#include "pipeline/plan_filter.h"
#include "pipeline/row_store.h"
#include "pipeline/sweep_spec.h"
#include "pipeline/versions.h"
#include "scenes/asset_path.h"
#include "scenes/scene.h"

namespace fxt {

enum class EffectKind { Ao, MotionBlur };
[[nodiscard]] const char* effectKindName(EffectKind kind);  // "ao", "motion_blur"

struct PlannedScene {
  std::string source;  // as the spec names it
  std::string id;      // unique in the plan and file-safe: the stem of its output files
  Scene scene;         // resolution and shutter of the spec applied
  bool ao = false;
  bool motionBlur = false;
  std::string skipped;  // why a scene runs nothing ("" when it runs something)
};

// The AO truth of one scene at one budget: one trace to the union of its settings' radii.
struct AoTruthJob {
  std::size_t scene = 0;
  std::size_t budget = 0;             // index into SweepSpec::aoTruths
  AoSettings settings;                // the budget with the radii filled in
  std::vector<std::string> keys;      // per radius
  std::vector<std::string> heightFieldKeys;  // per radius; empty without the height field
};

struct MbTruthJob {
  std::size_t scene = 0;
  std::size_t budget = 0;  // index into SweepSpec::mbTruths
  MbSettings settings;
  bool sharpFrame = false;  // nothing moves over the shutter: the truth is the sharp frame
  std::string key;          // the integration's cache key, or "sharp:<scene hash>"
};

struct RowJob {
  EffectKind effect = EffectKind::Ao;
  std::size_t scene = 0;
  std::size_t truth = 0;        // index into SweepPlan::aoTruths or ::mbTruths
  std::size_t radiusIndex = 0;  // AO: which radius of the truth
  std::string tier;             // the preset the setting starts from
  std::string setting;          // its label: the tier and every knob it changes
  std::optional<AoEffectSettings> ao;
  std::optional<MotionBlurSettings> motionBlur;
  std::string key;  // the row store's key: exact bits of everything that makes the row
};

struct SweepPlan {
  std::vector<PlannedScene> scenes;
  std::vector<AoTruthJob> aoTruths;
  std::vector<MbTruthJob> mbTruths;
  std::vector<RowJob> rows;  // grouped by scene, in spec order
  int timingRepeats = 3;
  std::size_t aoBudgets = 1;  // SweepSpec::aoTruths.size()
  std::size_t mbBudgets = 1;
};

// Loads every scene (nothing is traced). Throws fxt::Error for bad settings.
SweepPlan buildPlan(const SweepSpec& spec, const Versions& versions, const SceneLoadOptions& sceneOptions = {});

// Keeps the rows the filter matches; truths no row needs are not computed (truthHasRows), and
// scenes left without rows are skipped.
void applyFilter(SweepPlan& plan, const PlanFilter& filter);
[[nodiscard]] bool truthHasRows(const SweepPlan& plan, EffectKind effect, std::size_t truth);

// File stems under images/ (names are never paths: built from the scene id, a file-safe form of
// the setting and a prefix of the key, so no two jobs share one).
std::string rowImageStem(const SweepPlan& plan, const RowJob& row);
std::string aoTruthImageStem(const SweepPlan& plan, const AoTruthJob& truth, std::size_t radiusIndex);
std::string mbTruthImageStem(const SweepPlan& plan, const MbTruthJob& truth);

// One line of --dry-run.
struct PlanStep {
  std::string scene;   // the scene id
  std::string job;     // "gbuffer", "truth ao r=...", "truth mb", "shade+compare ..."
  std::string status;  // "cached", "stored", "to run", "skipped: ..."
};
std::vector<PlanStep> describePlan(const SweepPlan& plan, const GroundTruthCache& cache,
                                   const RowStore& rows);

}  // namespace fxt
