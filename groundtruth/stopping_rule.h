// Adaptive stopping that leaves the estimate and its error bar honest, shared by the AO and
// motion-blur truths (derivation and measurements: docs/ground-truth-statistics.md).
//
// A pixel's K replicates (independent scrambles) are split into two halves. Each half runs
// its own stopping rule on its own spread, but its estimate is read at the round where the
// *other* half stopped: a sample count that does not depend on its own samples. So each
// half's mean is an unbiased estimate at a fixed count, and its spread an unbiased variance
// estimate there, however the rule behaves (cross-fitting). Stopping on a pixel's own spread
// instead selects the rounds where the spread happened to be small, which biased bins of V
// by up to 4% of the target and thickened the error's tails. Both halves run until both have
// stopped; the result is the mean of the two halves' means.
//
// Where the halves are read decides how their spreads were selected: halves read at one round
// both met the rule there (spreads selected small), halves read apart include one read before
// it met the rule (selected large). The error bar scales the spread part by a factor for each
// case, measured under a Gaussian null: the variance stays unbiased and the far tails come
// down to Student's t15 (docs/ground-truth-statistics.md, "The rule's own tails"); without it
// the mixture had twice t15's tails at 6 sigma.
//
// Error bars never claim less than the resolution floor. A replicate's mean of m samples of a
// quantity whose samples are `range` apart moves in steps of range / m; an unbiased replicate
// of a value a fraction f of a step past a lattice point must spread over the two points
// around it at least, a variance of f (1 - f) (range / m)^2. Replicates that agree exactly
// have no spread, yet cannot have seen below one step: their claimed variance is that
// minimum at the average f (1/6), over the replicates.
#pragma once

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include "core/error.h"

namespace fxt {

class CrossFitStopping {
 public:
  // The spread part of a half's error is multiplied by kTogether where the halves are read at
  // one round, by kApart where they are read apart; each half's rule uses kTogether (its
  // error as claimed were it read where it stopped), so halves read together claim within the
  // target. Two factors for two conditions, solved under a Gaussian null (variance decay 1.5
  // per doubling, 3.2M points): the claimed variance stays unbiased over all points (as it is
  // with no factors, by the cross-fitting: what the noise-aware MSE subtracts), and |z| > 6
  // comes at t15's rate (twice it with no factors). Over decays 1 to 2 the variance ratio
  // stays within 1% of 1 and the tails within 0.86x to 1.12x of t15's.
  static constexpr double kTogether = 1.07;
  static constexpr double kApart = 0.97;

  // `channels`: the quantities estimated from the same samples (AO's radii, motion blur's
  // R, G, B); the rule stops on the worst. `target`: the standard error to stop at, or 0 for
  // a fixed budget (no rule: the joint spread of all replicates at the last round).
  CrossFitStopping(int replicates, int channels, double target)
      : K_(replicates), C_(channels), target_(target), half_(replicates / 2) {
    FXT_CHECK(replicates >= 2 && channels >= 1);
    FXT_CHECK_MSG(target == 0.0 || replicates >= 4, "adaptive stopping needs 4 replicates, got {}", replicates);
    value_.resize(static_cast<std::size_t>(C_));
    error_.resize(static_cast<std::size_t>(C_));
  }

  void start() {
    rounds_ = 0;
    stopped_[0] = stopped_[1] = -1;
  }

  // After the round that brought every replicate to m samples. sums[k * channels + c]: the
  // sum of replicate k's m contributions to channel c. range[h * channels + c]: how far apart
  // channel c's contributions can be, as half h (replicates [0, K/2) or the rest) knows it
  // (1 for AO's; the spread of the colors that half saw, for motion blur: each half's rule
  // must depend on its own samples only). `last`: the budget is spent. Returns true when
  // sampling stops; value() and stderr() then hold the result.
  bool round(int m, std::span<const double> sums, std::span<const double> range, bool last) {
    FXT_CHECK_EQ(sums.size(), static_cast<std::size_t>(K_) * static_cast<std::size_t>(C_));
    FXT_CHECK_EQ(range.size(), static_cast<std::size_t>(2 * C_));
    auto rangeOf = [&](int h, int c) { return range[static_cast<std::size_t>(h * C_ + c)]; };
    if (target_ == 0.0) {
      if (!last) return false;
      for (int c = 0; c < C_; ++c) {
        const Stats s = stats(m, sums, c, 0, K_, std::max(rangeOf(0, c), rangeOf(1, c)));
        value_[static_cast<std::size_t>(c)] = s.mean;
        error_[static_cast<std::size_t>(c)] = s.error(1.0);  // nothing selected: the spread as it is
      }
      return true;
    }
    const int r = rounds_++;
    // Grows to the most rounds seen, then stays: no allocation per pixel.
    if (history_.size() < static_cast<std::size_t>(rounds_ * 2 * C_)) history_.resize(static_cast<std::size_t>(rounds_ * 2 * C_));
    for (int h = 0; h < 2; ++h) {
      double worst = 0.0;
      for (int c = 0; c < C_; ++c) {
        const Stats s = stats(m, sums, c, h == 0 ? 0 : half_, h == 0 ? half_ : K_, rangeOf(h, c));
        at(r, c, h) = s;
        worst = std::max(worst, s.error(kTogether));
      }
      // Each half's own rule: its mean's error, as claimed were the halves read together,
      // within sqrt(2) of the target, so the mean of two such halves is within the target.
      if (stopped_[h] < 0 && (worst <= std::sqrt(2.0) * target_ || last)) stopped_[h] = r;
    }
    if (stopped_[0] < 0 || stopped_[1] < 0) return false;
    const double factor = stopped_[0] == stopped_[1] ? kTogether : kApart;
    for (int c = 0; c < C_; ++c) {
      // Half 0 at half 1's stopping round and the other way round.
      const Stats& a = at(stopped_[1], c, 0);
      const Stats& b = at(stopped_[0], c, 1);
      value_[static_cast<std::size_t>(c)] = 0.5 * (a.mean + b.mean);
      const double ea = a.error(factor), eb = b.error(factor);
      error_[static_cast<std::size_t>(c)] = 0.5 * std::sqrt(ea * ea + eb * eb);
    }
    return true;
  }

  [[nodiscard]] int half() const { return half_; }  // replicates [0, half) are the first half
  // After round() returned true: the round at which half h was read (the other half's
  // stopping round). Halves read at one round have spreads selected small there (both met the
  // rule), halves read apart large ones: what the error bar's factor depends on
  // (docs/ground-truth-statistics.md). Adaptive stopping only.
  [[nodiscard]] int readRound(int h) const {
    FXT_CHECK(target_ != 0.0);
    return stopped_[1 - h];
  }
  [[nodiscard]] double value(int channel) const { return value_[static_cast<std::size_t>(channel)]; }
  [[nodiscard]] double stderr(int channel) const { return error_[static_cast<std::size_t>(channel)]; }

  // Samples per replicate in the first round: at least minSamples / replicates, stretched by
  // less than 2x so that a doubling of it lands just past the count at which a half's floor
  // (of the unit step) first meets the target. With plain doubling from 4, a 0.005 target
  // would stop open pixels at 32 per replicate where 21 suffice: 6, 12, 24 gets there.
  // (Counts 3 or 5 times a power of two are unions of Sobol nets: as stratified as 2^k.)
  static int firstRound(int replicates, int minSamples, int maxSamples, double target) {
    const int perReplicateMax = std::max(1, maxSamples / replicates);
    const int base = std::min(perReplicateMax, (minSamples + replicates - 1) / replicates);
    if (!(target > 0.0)) return base;
    const double need = 1.0 / (std::sqrt(2.0) * target * std::sqrt(6.0 * (replicates / 2)));
    if (need <= base) return base;
    int doublings = 0;
    while (static_cast<double>(base) * (1 << (doublings + 1)) < need && doublings < 30) ++doublings;
    const int m0 = static_cast<int>(std::ceil(need / (1 << doublings)));
    return std::min(perReplicateMax, std::max(base, m0));
  }

  // The resolution floor of the mean of `replicates` replicates of m samples each:
  // range / (m sqrt(6 replicates)), 1.63 / N for 16 replicates of N / 16 samples.
  static double resolutionFloor(int replicates, int m, double range) {
    return range / (m * std::sqrt(6.0 * replicates));
  }

 private:
  struct Stats {
    double mean = 0.0;
    double spread = 0.0;  // the replicates' spread over sqrt(count)
    double floor = 0.0;   // the resolution floor
    // The error claimed with the spread part scaled by `factor` (1: the plain spread), floored.
    [[nodiscard]] double error(double factor) const { return std::max(factor * spread, floor); }
  };
  Stats& at(int round, int c, int h) { return history_[static_cast<std::size_t>((round * C_ + c) * 2 + h)]; }

  // The mean of replicates [first, end) of channel c, their spread over sqrt(count) (replicate
  // means are independent, identically distributed) and the resolution floor.
  [[nodiscard]] Stats stats(int m, std::span<const double> sums, int c, int first, int end, double range) const {
    const int n = end - first;
    double mean = 0.0;
    for (int k = first; k < end; ++k) mean += sums[static_cast<std::size_t>(k * C_ + c)] / m;
    mean /= n;
    double var = 0.0;
    for (int k = first; k < end; ++k) {
      const double d = sums[static_cast<std::size_t>(k * C_ + c)] / m - mean;
      var += d * d;
    }
    var /= n - 1;
    return {mean, std::sqrt(var / n), resolutionFloor(n, m, range)};
  }

  int K_, C_;
  double target_;
  int half_;                                // replicates [0, half_) and [half_, K)
  std::vector<Stats> history_;  // per round, channel and half
  int rounds_ = 0;
  int stopped_[2] = {-1, -1};  // each half's own stopping round
  std::vector<double> value_, error_;
};

}  // namespace fxt
