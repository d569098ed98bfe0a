// The columns of one result row, each family from one place: a setting's knobs through its
// effect's knob table, the comparison's metrics per mask, the device times, and the ground
// truth's own settings and statistics (docs/results.md is the dictionary of every column).
#pragma once

#include <string>
#include <vector>

#include "core/image.h"
#include "core/knob_table.h"
#include "groundtruth/ao_settings.h"
#include "groundtruth/mb_settings.h"
#include "metrics/comparison.h"
#include "pipeline/pass_timing.h"
#include "pipeline/result_table.h"

namespace fxt {

// Cell of a knob value; an unset knob holds its effective value (or nothing: no clamp).
Cell knobCell(const KnobValue& value);

// Every knob under its own name; a knob that may be unset also gets `<name>_source`:
// "set", or its unset word ("auto": the column holds the value the effect chose; "none").
template <typename Settings>
void addKnobColumns(ResultRow& row, const KnobTable<Settings>& table, const Settings& s) {
  for (const auto& k : table.knobs()) {
    const KnobValue v = k.get(s);
    const bool unset = std::holds_alternative<std::monostate>(v);
    row.set(k.info.name, knobCell(unset && k.effective ? k.effective(s) : v));
    if (!k.info.unsetWord.empty()) row.set(k.info.name + "_source", unset ? k.info.unsetWord : std::string("set"));
  }
}

// `<mask>.<metric>` for every mask and metric of the comparison.
void addComparisonColumns(ResultRow& row, const metrics::ComparisonResult& result);

// ms (median total), ms.min, ms.max, ms.<pass> (per-pass medians), timing_repeats.
void addTimingColumns(ResultRow& row, const std::vector<vk::PassTime>& medians, const TotalTime& total,
                      int repeats);

// gt.stderr_mean, gt.stderr_max, gt.samples_mean and gt.rays (samples summed over pixels: one
// ray each, the same whether the truth was computed now or read from the cache).
void addTruthImageColumns(ResultRow& row, const Image& truth, const char* stderrChannel,
                          const char* samplesChannel);

// The truth's settings: gt.sampler, gt.replicates, gt.min_samples, gt.max_samples,
// gt.target_stderr, gt.seed, and gt.weighting (AO) or gt.exposure (motion blur).
void addAoTruthSettingColumns(ResultRow& row, const AoSettings& s);
void addMbTruthSettingColumns(ResultRow& row, const MbSettings& s, double exposure);

}  // namespace fxt
