#include "pipeline/gate.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <set>
#include <cmath>

#include "core/file_name.h"
#include "core/image_io.h"
#include "metrics/comparison.h"
#include "pipeline/heatmap_png.h"
#include "pipeline/row_columns.h"
#include "pipeline/stability_columns.h"

namespace fxt {

namespace fs = std::filesystem;

const char* gateStatusName(GateStatus status) {
  switch (status) {
    case GateStatus::Pass: return "pass";
    case GateStatus::Warn: return "warn";
    case GateStatus::Fail: return "fail";
    case GateStatus::New: return "new";
  }
  return "?";
}

namespace {

constexpr std::array<const char*, 4> kMasks = {"all", "edges", "moving", "static"};

// Per mask, what the truth's noise can do to a difference between two outputs scored against
// the same truth g = g0 + e (e_i independent, standard error s_i): the difference of their MSEs
// is mean((c - b)(c + b - 2 g0)) - 2 mean((c - b) e), so its noise is 2 sqrt(sum (c-b)^2 s^2) / N;
// of their MAEs and |biases|, at most 2 sqrt(sum over pixels where they differ of s^2) / N.
// Percentiles, the max and FLIP move with single pixels: bounded by the rms stderr there.
struct NoiseScale {
  double mse = 0.0, mean = 0.0, pixel = 0.0;
};

NoiseScale noiseOf(const Image& truth, const Image& candidate, const Image& baseline,
                   const metrics::ComparisonConfig& config, const metrics::Mask& mask) {
  NoiseScale out;
  if (config.referenceStderrChannels.empty()) return out;  // a sharp frame: the truth is exact
  double sumD2S2 = 0.0, sumS2Differ = 0.0, sumS2 = 0.0;
  std::size_t n = 0;
  for (std::size_t c = 0; c < config.referenceChannels.size(); ++c) {
    const auto g = truth.channel(config.referenceChannels[c]);
    const auto s = truth.channel(config.referenceStderrChannels[c]);
    const auto a = candidate.channel(config.candidateChannels[c]);
    const auto b = baseline.channel(config.candidateChannels[c]);
    for (std::size_t i = 0; i < g.size(); ++i) {
      if (!mask[i] || !std::isfinite(g[i]) || !std::isfinite(s[i]) || !std::isfinite(a[i]) || !std::isfinite(b[i])) continue;
      const double d = double(a[i]) - double(b[i]);
      const double s2 = double(s[i]) * double(s[i]);
      sumD2S2 += d * d * s2;
      if (d != 0.0) sumS2Differ += s2;
      sumS2 += s2;
      ++n;
    }
  }
  if (n == 0) return out;
  out.mse = 2.0 * std::sqrt(sumD2S2) / double(n);
  out.mean = 2.0 * std::sqrt(sumS2Differ) / double(n);
  out.pixel = sumS2Differ > 0.0 ? std::sqrt(sumS2 / double(n)) : 0.0;
  return out;
}

struct OutputDiff {
  double changed = 0.0, maxDiff = 0.0, meanDiff = 0.0, flip = 0.0;
  std::size_t pixels = 0;
  Image heat;  // |candidate - baseline|, channel mean; NaN outside the mask
};

OutputDiff outputDiff(const Image& candidate, const Image& baseline, const metrics::ComparisonConfig& config,
                      const metrics::Mask& mask, const Image& truth, double threshold) {
  OutputDiff d;
  d.heat = Image(candidate.width(), candidate.height());
  auto heat = d.heat.addChannel("diff", std::numeric_limits<float>::quiet_NaN());
  std::size_t changed = 0;
  double sum = 0.0;
  const auto g = truth.channel(config.referenceChannels[0]);
  for (std::size_t i = 0; i < heat.size(); ++i) {
    if (!mask[i] || !std::isfinite(g[i])) continue;  // sky: nothing to see
    double diff = 0.0;
    for (const auto& ch : config.candidateChannels) {
      diff += std::abs(double(candidate.channel(ch)[i]) - double(baseline.channel(ch)[i]));
    }
    diff /= double(config.candidateChannels.size());
    heat[i] = static_cast<float>(diff);
    changed += diff > threshold;
    d.maxDiff = std::max(d.maxDiff, diff);
    sum += diff;
    ++d.pixels;
  }
  if (d.pixels == 0) return d;
  d.changed = double(changed) / double(d.pixels);
  d.meanDiff = sum / double(d.pixels);
  // FLIP between the two outputs: the baseline is the reference the candidate moved from.
  metrics::ComparisonConfig flip;
  flip.referenceChannels = config.candidateChannels;
  flip.candidateChannels = config.candidateChannels;
  flip.masks = {mask};
  flip.metrics.errorStats = false;
  flip.metrics.ssim = false;
  flip.metrics.affineFit = false;
  const auto result = metrics::compare(baseline, candidate, flip);
  d.flip = result.rows.front().flip.value_or(0.0);
  return d;
}

double truthMetric(const ResultRow& row, const std::string& mask, const std::string& metric) {
  const auto get = [&](const std::string& m) { return row.number(mask + "." + m).value_or(std::nan("")); };
  if (metric == "abs_bias") return std::abs(get("bias"));
  if (metric == "ssim_loss") return 1.0 - get("ssim");
  return get(metric);
}

double truthNoise(const std::string& metric, const NoiseScale& n, double rmseA, double rmseB) {
  if (metric == "rmse" || metric == "affine_rmse") return n.mse / std::max(rmseA + rmseB, 1e-12);
  if (metric == "mae" || metric == "abs_bias") return n.mean;
  return n.pixel;  // p50, p95, p99, max, flip, ssim_loss
}

}  // namespace

GateJudge::GateJudge(const GateOptions& options, const Baseline& baseline)
    : options_(options), baseline_(baseline), candidate_(options.output / "candidate") {
  fs::create_directories(options.output / "heatmaps");
}

void GateJudge::operator()(const RowContext& ctx) {
  GateRowVerdict v;
  v.id = rowIdentity(ctx.row);
  v.row = ctx.row;
  candidate_.add(ctx.row, ctx.candidate);
  // Output outside the effect's range fails whatever the tolerances and the baseline
  // (docs/gate.md; non-finite output never gets this far: the run refuses it, exit 2).
  const std::int64_t outside = outOfRangeCount(ctx.row);
  if (outside > 0) {
    GateCheck c;
    c.kind = "range", c.mask = "all", c.metric = "out_of_range";
    c.candidate = c.growth = static_cast<double>(outside);
    c.level = Limit::Level::Fail;
    v.checks.push_back(c);
    v.notes.push_back(fmt::format("{} output pixels outside the effect's range: always a failure", outside));
  }
  const auto it = baseline_.entries.find(v.id);
  if (it == baseline_.entries.end()) {
    v.status = outside > 0 ? GateStatus::Fail : GateStatus::New;
    if (outside > 0) v.severity = 1e9;
    v.notes.push_back("no baseline row: approve it to gate it");
    verdict_.rows.push_back(std::move(v));
    return;
  }
  const BaselineEntry& entry = it->second;
  const Image baseImage = loadBaselineImage(options_.baseline, entry);
  if (baseImage.width() != ctx.candidate.width() || baseImage.height() != ctx.candidate.height()) {
    throw makeError("baseline {}: {} is {}x{}, the candidate {}x{}: recreate the baseline at this resolution",
                    options_.baseline.string(), v.id, baseImage.width(), baseImage.height(), ctx.candidate.width(),
                    ctx.candidate.height());
  }
  if (entry.row.text("gt.key") != ctx.row.text("gt.key")) {
    v.notes.push_back("the truth changed since the baseline (another GT version, seed or budget): the "
                      "baseline's output is re-scored against this run's truth");
  }
  // The baseline's output against this run's truth, exactly as the candidate was scored.
  const metrics::ComparisonResult rescored = metrics::compare(ctx.truth, baseImage, ctx.config);
  ResultRow base;
  addComparisonColumns(base, rescored);
  const std::string scene = ctx.row.text("scene_id"), effect = ctx.row.text("effect"),
                    setting = ctx.row.text("setting");

  for (std::size_t m = 0; m < ctx.config.masks.size(); ++m) {
    const metrics::Mask& mask = ctx.config.masks[m];
    const std::string maskName = mask.name();
    const Tolerances::Resolved limits = options_.tolerances.resolve(scene, effect, setting, maskName);
    if (limits.truth.empty() && limits.output.empty()) continue;
    if (ctx.row.number(maskName + ".pixels").value_or(0.0) == 0.0) continue;  // nothing there (no motion)
    const NoiseScale noise = noiseOf(ctx.truth, ctx.candidate, baseImage, ctx.config, mask);
    const double z = options_.tolerances.noiseZ;
    const double rmseC = truthMetric(ctx.row, maskName, "rmse"), rmseB = truthMetric(base, maskName, "rmse");
    for (const auto& [metric, limit] : limits.truth) {
      GateCheck c;
      c.kind = "truth", c.mask = maskName, c.metric = metric;
      c.candidate = truthMetric(ctx.row, maskName, metric);
      c.baseline = truthMetric(base, maskName, metric);
      if (!std::isfinite(c.candidate) && !std::isfinite(c.baseline)) continue;  // not measured (FLIP off)
      c.growth = c.candidate - c.baseline;
      c.noise = z * truthNoise(metric, noise, rmseC, rmseB);
      c.warnLimit = limit.warnLimit(c.baseline);
      c.failLimit = limit.failLimit(c.baseline);
      // Only growth past what the truth's noise could explain counts.
      const double significant = c.growth > c.noise ? c.growth - c.noise : 0.0;
      c.level = limit.judge(std::isfinite(c.growth) ? significant : c.growth, c.baseline);
      v.checks.push_back(c);
    }
    if (!limits.output.empty()) {
      const OutputDiff d = outputDiff(ctx.candidate, baseImage, ctx.config, mask, ctx.truth, limits.changedThreshold);
      for (const auto& [metric, limit] : limits.output) {
        GateCheck c;
        c.kind = "output", c.mask = maskName, c.metric = metric;
        c.candidate = metric == "changed_pixels" ? d.changed
                      : metric == "max_diff"     ? d.maxDiff
                      : metric == "mean_diff"    ? d.meanDiff
                                                 : d.flip;
        c.growth = c.candidate;
        c.warnLimit = limit.warnLimit(0.0);
        c.failLimit = limit.failLimit(0.0);
        c.level = limit.judge(c.growth, 0.0);
        v.checks.push_back(c);
      }
      const bool failing = std::any_of(v.checks.begin(), v.checks.end(),
                                       [](const GateCheck& c) { return c.level == Limit::Level::Fail; });
      if (failing && maskName == "all" && d.maxDiff > 0.0) {
        v.heatmap = "heatmaps/" + safeFileStem(v.id) + ".png";
        writeHeatmapPng(d.heat.channel("diff"), d.heat.width(), d.heat.height(), d.maxDiff,
                        "|candidate - baseline|", options_.output / v.heatmap);
      }
    }
  }
  // Device time: reported always (the row keeps both), gated only when asked.
  GateCheck t;
  t.kind = "time", t.mask = "all", t.metric = "ms";
  t.baseline = entry.row.number("ms").value_or(std::nan(""));
  t.candidate = ctx.row.number("ms").value_or(std::nan(""));
  t.growth = t.candidate - t.baseline;
  if (options_.gateTime && options_.tolerances.time && std::isfinite(t.growth)) {
    t.warnLimit = options_.tolerances.time->warnLimit(t.baseline);
    t.failLimit = options_.tolerances.time->failLimit(t.baseline);
    t.level = options_.tolerances.time->judge(t.growth, t.baseline);
  } else {
    t.warnLimit = t.failLimit = std::numeric_limits<double>::infinity();
  }
  v.checks.push_back(t);

  v.status = GateStatus::Pass;
  for (const auto& c : v.checks) {
    if (c.level == Limit::Level::Fail) v.status = GateStatus::Fail;
    if (c.level == Limit::Level::Warn && v.status == GateStatus::Pass) v.status = GateStatus::Warn;
    if (std::isfinite(c.failLimit) && c.failLimit > 0.0) {
      const double significant = c.growth - c.noise;
      v.severity = std::max(v.severity, significant / c.failLimit);
    } else if (c.level == Limit::Level::Fail) {
      v.severity = std::max(v.severity, 1e9);
    }
  }
  verdict_.rows.push_back(std::move(v));
}

GateVerdict GateJudge::finish(const Versions& versions, const PlanFilter& filter) {
  GateVerdict out = std::move(verdict_);
  std::set<std::string> seen;
  for (auto& r : out.rows) {
    seen.insert(r.id);
    switch (r.status) {
      case GateStatus::Pass: ++out.passed; break;
      case GateStatus::Warn: ++out.warned; break;
      case GateStatus::Fail: ++out.failed; break;
      case GateStatus::New: ++out.fresh; break;
    }
  }
  for (const auto& [id, entry] : baseline_.entries) {
    if (!seen.count(id) && filterMatchesRow(filter, entry.row)) out.notInPlan.push_back(id);
  }
  const auto meta = baseline_.meta.value("versions", nlohmann::json::object());
  const auto drift = [&](const char* what, const std::string& now) {
    const std::string then = meta.value(what, std::string());
    if (!then.empty() && then != now) {
      out.notes.push_back(fmt::format("{} differs from the baseline's: {} (baseline) vs {} (this run)", what, then, now));
    }
  };
  drift("device", versions.device);
  drift("fxtruth", versions.fxtruth);
  drift("embree", versions.embree);
  drift("glslang", versions.glslang);
  if (out.passed + out.warned + out.failed == 0) {
    throw makeError("baseline {}: none of this run's {} rows has a baseline row: nothing was gated "
                    "(make one with `fxtruth baseline create`)",
                    options_.baseline.string(), out.rows.size());
  }
  out.status = out.failed ? GateStatus::Fail : (out.warned || out.fresh || !out.notInPlan.empty()) ? GateStatus::Warn
                                                                                                  : GateStatus::Pass;
  std::stable_sort(out.rows.begin(), out.rows.end(),
                   [](const GateRowVerdict& a, const GateRowVerdict& b) { return a.severity > b.severity; });
  nlohmann::json candidateMeta = baseline_.meta;
  candidateMeta["versions"] = {{"fxtruth", versions.fxtruth}, {"embree", versions.embree},
                               {"glslang", versions.glslang}, {"device", versions.device},
                               {"shaders", versions.shadersHash}};
  candidate_.commit(candidateMeta);
  return out;
}

}  // namespace fxt
