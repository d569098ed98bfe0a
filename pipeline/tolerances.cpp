#include "pipeline/tolerances.h"

#include <fnmatch.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "core/error.h"
#include "scenes/json_fields.h"

namespace fxt {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double limitOf(const std::optional<double>& abs, const std::optional<double>& rel, double baseline) {
  if (!abs && !rel) return kInf;
  return std::max(abs.value_or(0.0), rel.value_or(0.0) * std::abs(baseline));
}

const std::set<std::string> kTruthMetrics = {"rmse", "mae", "flip", "abs_bias", "p50", "p95", "p99", "max",
                                             "affine_rmse", "ssim_loss"};
const std::set<std::string> kOutputMetrics = {"changed_pixels", "max_diff", "mean_diff", "flip"};

Limit readLimit(const json& v, const std::string& where) {
  JsonFields f(v, where);
  Limit l;
  const auto opt = [&](const char* key) -> std::optional<double> {
    if (!f.has(key)) return std::nullopt;
    const double x = f.number(key);
    if (!(x >= 0.0) || !std::isfinite(x)) throw makeError("{}: {} must be a finite number >= 0", f.at(key), x);
    return x;
  };
  l.warnAbs = opt("warn_abs");
  l.warnRel = opt("warn_rel");
  l.failAbs = opt("fail_abs");
  l.failRel = opt("fail_rel");
  f.rejectUnknown();
  return l;
}

std::map<std::string, Limit> readLimits(const json& v, const std::string& where, const std::set<std::string>& known) {
  if (!v.is_object()) throw makeError("{}: expected an object of metrics", where);
  std::map<std::string, Limit> out;
  for (const auto& [metric, limit] : v.items()) {
    if (!known.count(metric)) {
      std::string names;
      for (const auto& k : known) names += (names.empty() ? "" : ", ") + k;
      throw makeError("{}.{}: unknown metric (known: {})", where, metric, names);
    }
    out[metric] = readLimit(limit, where + "." + metric);
  }
  return out;
}

std::string globOf(JsonFields& f, const char* key) {
  const std::string g = f.string(key, std::string("*"));
  if (g.empty()) throw makeError("{}: an empty pattern matches nothing", f.at(key));
  return g;
}

}  // namespace

bool globMatch(const std::string& pattern, const std::string& text) {
  return ::fnmatch(pattern.c_str(), text.c_str(), 0) == 0;
}

Limit::Level Limit::judge(double growth, double baseline) const {
  if (!std::isfinite(growth)) return growth > 0 ? Level::Fail : Level::Pass;
  if (growth > failLimit(baseline)) return Level::Fail;
  if (growth > warnLimit(baseline)) return Level::Warn;
  return Level::Pass;
}

double Limit::failLimit(double baseline) const { return limitOf(failAbs, failRel, baseline); }
double Limit::warnLimit(double baseline) const { return limitOf(warnAbs, warnRel, baseline); }

Tolerances::Resolved Tolerances::resolve(const std::string& scene, const std::string& effect,
                                         const std::string& setting, const std::string& mask) const {
  Resolved r;
  for (const auto& rule : rules) {
    if (!globMatch(rule.scene, scene) || !globMatch(rule.effect, effect) || !globMatch(rule.setting, setting) ||
        !globMatch(rule.mask, mask)) {
      continue;
    }
    for (const auto& [m, l] : rule.truth) r.truth[m] = l;
    for (const auto& [m, l] : rule.output) r.output[m] = l;
    if (rule.changedThreshold) r.changedThreshold = *rule.changedThreshold;
  }
  return r;
}

Tolerances parseTolerances(const std::string& text, const fs::path& file) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    throw makeError("{}: malformed JSON: {}", file.string(), e.what());
  }
  JsonFields top(doc, file.string());
  Tolerances t;
  t.noiseZ = top.number("noise_z", t.noiseZ);
  if (!(t.noiseZ >= 1.0 && t.noiseZ <= 10.0)) throw makeError("{}: {} must be in [1, 10]", top.at("noise_z"), t.noiseZ);
  const json* rules = top.value("rules", true);
  if (!rules->is_array() || rules->empty()) throw makeError("{}: expected a non-empty list of rules", top.at("rules"));
  for (std::size_t i = 0; i < rules->size(); ++i) {
    JsonFields f((*rules)[i], fmt::format("{}[{}]", top.at("rules"), i));
    ToleranceRule rule;
    rule.scene = globOf(f, "scene");
    rule.effect = globOf(f, "effect");
    rule.setting = globOf(f, "setting");
    rule.mask = globOf(f, "mask");
    if (const json* v = f.value("truth")) rule.truth = readLimits(*v, f.at("truth"), kTruthMetrics);
    if (const json* v = f.value("output")) rule.output = readLimits(*v, f.at("output"), kOutputMetrics);
    if (f.has("changed_threshold")) {
      const double x = f.number("changed_threshold");
      if (!(x > 0.0 && x < 1e6)) throw makeError("{}: {} must be in (0, 1e6)", f.at("changed_threshold"), x);
      rule.changedThreshold = x;
    }
    f.rejectUnknown();
    t.rules.push_back(std::move(rule));
  }
  if (const json* time = top.value("time")) t.time = readLimit(*time, top.at("time"));
  top.rejectUnknown();
  return t;
}

Tolerances loadTolerances(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw makeError("{}: not a tolerances file (missing, or not a regular file)", file.string());
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  if (!in) throw makeError("{}: cannot read", file.string());
  return parseTolerances(text.str(), file);
}

// Truth limits: a real regression of the size the gate must catch (AO 0.05 darker, half the
// taps, a broken tile size) moves RMSE by 1e-2 and more; 2% or 5e-4, whichever is larger, is
// past run-to-run noise of the metrics (the noise term handles the truth's own noise). Output
// limits: an unchanged shader reproduces its output bit for bit on one device, so anything a
// reviewer could see (1/255 on a visible fraction of pixels) fails.
Tolerances defaultTolerances() {
  return parseTolerances(R"({
    "noise_z": 3,
    "rules": [
      {"mask": "all",
       "truth": {"rmse": {"warn_abs": 0.0002, "warn_rel": 0.01, "fail_abs": 0.0005, "fail_rel": 0.02},
                 "flip": {"warn_abs": 0.0005, "warn_rel": 0.01, "fail_abs": 0.001, "fail_rel": 0.02},
                 "abs_bias": {"warn_abs": 0.0005, "fail_abs": 0.002},
                 "p99": {"warn_abs": 0.001, "warn_rel": 0.02, "fail_abs": 0.003, "fail_rel": 0.05}},
       "output": {"changed_pixels": {"warn_abs": 0, "fail_abs": 0.001},
                  "max_diff": {"warn_abs": 0.0005, "fail_abs": 0.02},
                  "mean_diff": {"warn_abs": 0.00005, "fail_abs": 0.0005},
                  "flip": {"warn_abs": 0.0002, "fail_abs": 0.002}},
       "changed_threshold": 0.00392156862745098}
    ],
    "time": {"warn_rel": 0.25, "fail_rel": 0.5}
  })",
                         "built-in tolerances");
}

}  // namespace fxt
