// `--shard I/N`: the plan's row jobs split into N parts for N processes (hosts, Slurm array
// tasks) sharing one store. A truth and every row that needs it form one group, so each truth
// is computed by one shard; groups go largest first to the least-loaded shard (ties by key and
// shard index): a pure function of the plan and N, the same on every host.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pipeline/sweep_plan.h"

namespace fxt {

struct ShardSelection {
  int index = 0;  // [0, count)
  int count = 1;
};

// "I/N" with 0 <= I < N <= 100000; throws fxt::Error naming the text.
ShardSelection parseShardSelection(const std::string& text);

// A truth job (or several of one key: scenes of identical content) and its rows.
struct TruthGroup {
  EffectKind effect = EffectKind::Ao;
  std::vector<std::size_t> truths;  // into SweepPlan::aoTruths or ::mbTruths
  std::vector<std::size_t> rows;    // into SweepPlan::rows
  std::string key;                  // the truth's cache key: the partition's tie-break
  std::string label;                // "cornell-box truth ao r=0.5"
  std::int64_t rays = 0;            // cost_model.h, each truth once
  std::int64_t rowPixels = 0;       // of its rows, summed
  std::int64_t tapPixels = 0;       // of its rows
  std::int64_t truthMicros = 0;     // at the reference rates (cost_model.h)
  std::int64_t rowMicros = 0;
  [[nodiscard]] std::int64_t cost() const;  // microseconds at the reference rates
};

struct ShardPartition {
  int count = 1;
  std::vector<TruthGroup> groups;  // in plan order
  std::vector<int> shardOf;        // per group
  std::vector<std::int64_t> load;  // per shard, microseconds at the reference rates

  // Largest shard over the mean (1: perfect); the largest group bounds it from below.
  [[nodiscard]] double imbalance() const;
  // Why the groups cannot be balanced over `count` shards ("" when they can be).
  [[nodiscard]] std::string coarseness() const;
};

// The groups of the plan's rows (after --filter), with their costs.
std::vector<TruthGroup> truthGroups(const SweepPlan& plan);

ShardPartition partitionPlan(const SweepPlan& plan, int count);

// Keeps the rows of shard `selection.index`; scenes left without rows are skipped ("in
// another shard"), and truths without rows are not computed (truthHasRows).
void keepShard(SweepPlan& plan, const ShardPartition& partition, int index);

}  // namespace fxt
