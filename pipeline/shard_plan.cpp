#include "pipeline/shard_plan.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <map>
#include <numeric>

#include "core/error.h"
#include "pipeline/cost_model.h"

namespace fxt {

namespace {

bool parseInt(std::string_view text, int& out) {
  if (text.empty()) return false;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  return ec == std::errc() && end == text.data() + text.size();
}

// "max 128, stderr 0.05": which budget of the truth axis a group is.
std::string budget(int maxSamples, double targetStderr) {
  return fmt::format("max {}, stderr {}", maxSamples, targetStderr);
}

}  // namespace

ShardSelection parseShardSelection(const std::string& text) {
  const auto slash = text.find('/');
  ShardSelection s;
  if (slash == std::string::npos || !parseInt(std::string_view(text).substr(0, slash), s.index) ||
      !parseInt(std::string_view(text).substr(slash + 1), s.count)) {
    throw makeError("--shard '{}': expected I/N (shard I of N, counted from 0), e.g. 0/4", text);
  }
  if (s.count < 1 || s.count > 100000) throw makeError("--shard '{}': N must be in [1, 100000]", text);
  if (s.index < 0 || s.index >= s.count) {
    throw makeError("--shard '{}': I must be in [0, {}] (shards count from 0)", text, s.count - 1);
  }
  return s;
}

std::int64_t TruthGroup::cost() const { return truthMicros + rowMicros; }

double ShardPartition::imbalance() const {
  const std::int64_t total = std::accumulate(load.begin(), load.end(), std::int64_t{0});
  if (total == 0 || load.empty()) return 1.0;
  const double mean = static_cast<double>(total) / static_cast<double>(load.size());
  return static_cast<double>(*std::max_element(load.begin(), load.end())) / mean;
}

std::string ShardPartition::coarseness() const {
  if (groups.size() < static_cast<std::size_t>(count)) {
    return fmt::format("only {} truth groups for {} shards: {} shards get nothing (a truth and its rows "
                       "are never split)",
                       groups.size(), count, count - static_cast<int>(groups.size()));
  }
  const std::int64_t total = std::accumulate(load.begin(), load.end(), std::int64_t{0});
  std::int64_t largest = 0;
  for (const auto& g : groups) largest = std::max(largest, g.cost());
  if (total > 0 && static_cast<double>(largest) * count > 1.25 * static_cast<double>(total)) {
    return fmt::format("the largest truth group ({}) is {:.0f}% of the work: no partition into {} shards "
                       "brings the largest shard below that",
                       std::find_if(groups.begin(), groups.end(), [&](const TruthGroup& g) { return g.cost() == largest; })->label,
                       100.0 * static_cast<double>(largest) / static_cast<double>(total), count);
  }
  return "";
}

std::vector<TruthGroup> truthGroups(const SweepPlan& plan) {
  std::vector<TruthGroup> groups;
  std::map<std::pair<EffectKind, std::string>, std::size_t> byKey;
  const auto groupFor = [&](EffectKind effect, std::size_t truth, const std::string& key, std::string label,
                            std::int64_t rays) -> TruthGroup& {
    auto [it, fresh] = byKey.try_emplace({effect, key}, groups.size());
    if (fresh) {
      TruthGroup g;
      g.effect = effect;
      g.key = key;
      g.label = std::move(label);
      g.rays = rays;  // identical content: one truth computed once, whichever job asks first
      g.truthMicros = truthCostMicros(effect, rays);
      groups.push_back(std::move(g));
    }
    TruthGroup& g = groups[it->second];
    if (std::find(g.truths.begin(), g.truths.end(), truth) == g.truths.end()) g.truths.push_back(truth);
    return g;
  };
  for (std::size_t r = 0; r < plan.rows.size(); ++r) {
    const RowJob& row = plan.rows[r];
    const std::string& scene = plan.scenes[row.scene].id;
    TruthGroup* g = nullptr;
    if (row.effect == EffectKind::Ao) {
      const AoTruthJob& t = plan.aoTruths[row.truth];
      // Every radius of one trace, and the height field, are made together: the first key names them.
      g = &groupFor(EffectKind::Ao, row.truth, t.keys.front(),
                    fmt::format("{} truth ao r={} ({})", scene, fmt::join(t.settings.radii, ","),
                                budget(t.settings.maxSamples, t.settings.targetStderr)),
                    aoTruthRays(plan, t));
    } else {
      const MbTruthJob& t = plan.mbTruths[row.truth];
      g = &groupFor(EffectKind::MotionBlur, row.truth, t.key, fmt::format("{} truth mb ({})", scene, budget(t.settings.maxSamples, t.settings.targetStderr)),
                    mbTruthRays(plan, t));
    }
    g->rows.push_back(r);
    g->tapPixels += rowTapPixels(plan, row);
    g->rowPixels += rowPixels(plan, row);
    g->rowMicros += rowCostMicros(rowPixels(plan, row), rowTapPixels(plan, row));
  }
  return groups;
}

ShardPartition partitionPlan(const SweepPlan& plan, int count) {
  FXT_CHECK(count >= 1);
  ShardPartition p;
  p.count = count;
  p.groups = truthGroups(plan);
  p.shardOf.assign(p.groups.size(), -1);
  p.load.assign(static_cast<std::size_t>(count), 0);
  std::vector<std::size_t> order(p.groups.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const TruthGroup& ga = p.groups[a];
    const TruthGroup& gb = p.groups[b];
    if (ga.cost() != gb.cost()) return ga.cost() > gb.cost();
    if (ga.effect != gb.effect) return ga.effect < gb.effect;
    return ga.key < gb.key;
  });
  for (const std::size_t g : order) {
    // min_element keeps the first of equal loads: the lowest shard index.
    const auto least = std::min_element(p.load.begin(), p.load.end());
    p.shardOf[g] = static_cast<int>(least - p.load.begin());
    *least += p.groups[g].cost();
  }
  return p;
}

void keepShard(SweepPlan& plan, const ShardPartition& partition, int index) {
  FXT_CHECK(index >= 0 && index < partition.count);
  std::vector<bool> keep(plan.rows.size(), false);
  for (std::size_t g = 0; g < partition.groups.size(); ++g) {
    if (partition.shardOf[g] != index) continue;
    for (const std::size_t r : partition.groups[g].rows) keep[r] = true;
  }
  std::vector<RowJob> kept;
  for (std::size_t r = 0; r < plan.rows.size(); ++r) {
    if (keep[r]) kept.push_back(std::move(plan.rows[r]));
  }
  plan.rows = std::move(kept);
  for (std::size_t i = 0; i < plan.scenes.size(); ++i) {
    const bool any = std::any_of(plan.rows.begin(), plan.rows.end(), [&](const RowJob& r) { return r.scene == i; });
    if (!any && plan.scenes[i].skipped.empty()) {
      plan.scenes[i].skipped = fmt::format("its rows are in other shards than {}/{}", index, partition.count);
    }
  }
}

}  // namespace fxt
