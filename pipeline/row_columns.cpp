#include "pipeline/row_columns.h"

#include <cmath>
#include <limits>

namespace fxt {

Cell knobCell(const KnobValue& value) {
  return std::visit(
      [](const auto& v) -> Cell {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::monostate>) {
          return std::numeric_limits<double>::quiet_NaN();
        } else {
          return v;
        }
      },
      value);
}

void addComparisonColumns(ResultRow& row, const metrics::ComparisonResult& result) {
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

void addTimingColumns(ResultRow& row, const std::vector<vk::PassTime>& medians, const TotalTime& total,
                      int repeats) {
  row.set("ms", total.medianMs).set("ms.min", total.minMs).set("ms.max", total.maxMs);
  for (const auto& t : medians) row.set("ms." + t.pass, t.nanoseconds * 1e-6);
  row.set("timing_repeats", std::int64_t{repeats});
}

void addTruthImageColumns(ResultRow& row, const Image& truth, const char* stderrChannel,
                          const char* samplesChannel) {
  const auto se = truth.channel(stderrChannel);
  const auto n = truth.channel(samplesChannel);
  double seSum = 0.0, seMax = 0.0, samples = 0.0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < se.size(); ++i) {
    if (std::isfinite(n[i])) samples += n[i];
    if (!std::isfinite(se[i])) continue;  // sky: no surface, no value
    seSum += se[i];
    seMax = std::max(seMax, double(se[i]));
    ++count;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  row.set("gt.stderr_mean", count ? seSum / double(count) : nan).set("gt.stderr_max", count ? seMax : nan);
  row.set("gt.samples_mean", count ? samples / double(count) : nan);
  row.set("gt.rays", static_cast<std::int64_t>(samples));
}

namespace {

template <typename Settings>
void addBudget(ResultRow& row, const Settings& s) {
  row.set("gt.sampler", std::string(toString(s.sampler)));
  row.set("gt.replicates", std::int64_t{s.replicates});
  row.set("gt.min_samples", std::int64_t{s.minSamples}).set("gt.max_samples", std::int64_t{s.maxSamples});
  row.set("gt.target_stderr", s.targetStderr).set("gt.seed", static_cast<std::int64_t>(s.seed));
}

}  // namespace

void addAoTruthSettingColumns(ResultRow& row, const AoSettings& s) {
  addBudget(row, s);
  row.set("gt.weighting", std::string(toString(s.weighting)));
}

void addMbTruthSettingColumns(ResultRow& row, const MbSettings& s, double exposure) {
  addBudget(row, s);
  row.set("gt.exposure", exposure);
}

}  // namespace fxt
