// A gate's tolerances as data (docs/gate.md): rules matched by scene, effect, setting and mask
// globs; per metric an absolute and a relative limit at a warn and a fail level. Two kinds of
// checks: against the truth (a metric may not grow by more than its limit, and only growth the
// ground truth's noise cannot explain counts) and against the baseline's own output (how far
// the candidate's image moved). Device time only when asked.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace fxt {

// A limit on growth: it is exceeded when growth > max(abs, rel * |baseline|). Unset levels never
// trigger.
struct Limit {
  std::optional<double> warnAbs, warnRel, failAbs, failRel;

  enum class Level { Pass, Warn, Fail };
  [[nodiscard]] Level judge(double growth, double baseline) const;
  [[nodiscard]] double failLimit(double baseline) const;  // inf when no fail level
  [[nodiscard]] double warnLimit(double baseline) const;
};

// Output checks: `changed_pixels` is the fraction of pixels whose |candidate - baseline|
// exceeds `changedThreshold`.
struct ToleranceRule {
  std::string scene = "*", effect = "*", setting = "*", mask = "*";
  std::map<std::string, Limit> truth;   // rmse, flip, abs_bias, p99 (any <mask>.<metric> name)
  std::map<std::string, Limit> output;  // changed_pixels, max_diff, mean_diff, flip
  std::optional<double> changedThreshold;
};

struct Tolerances {
  double noiseZ = 3.0;  // a truth metric's growth counts only past z standard errors of GT noise
  std::vector<ToleranceRule> rules;  // later rules override earlier ones, metric by metric
  std::optional<Limit> time;         // device time (ms), relative growth; only with --gate-time

  struct Resolved {
    std::map<std::string, Limit> truth, output;
    double changedThreshold = 1.0 / 255.0;
  };
  // The limits that apply to one row and mask.
  [[nodiscard]] Resolved resolve(const std::string& scene, const std::string& effect,
                                 const std::string& setting, const std::string& mask) const;
};

// Throws fxt::Error naming the file and field; unknown fields and metrics are errors.
Tolerances parseTolerances(const std::string& text, const std::filesystem::path& file);
Tolerances loadTolerances(const std::filesystem::path& file);
// The defaults (sweeps/gate.tolerances.json holds the same as a file to copy and edit).
Tolerances defaultTolerances();

// fnmatch-style glob: '*' and '?'.
bool globMatch(const std::string& pattern, const std::string& text);

}  // namespace fxt
