#include "pipeline/sweep_spec.h"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "pipeline/stress_axes.h"
#include "scenes/json_fields.h"
#include "scenes/scene_library.h"

namespace fxt {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The truth object with every budget field given as an array expanded into the grid of its
// combinations (setting_grid.h); `scalars` are read once and may not vary.
std::vector<nlohmann::json> budgetGrid(const json& v, const std::string& where,
                                       const std::vector<std::string>& scalars) {
  if (!v.is_object()) throw makeError("{}: expected an object", where);
  json varying = json::object();
  for (const auto& [key, value] : v.items()) {
    const bool scalar = std::find(scalars.begin(), scalars.end(), key) != scalars.end();
    if (scalar && value.is_array()) {
      throw makeError("{}.{}: a single value: it is not a budget axis", where, key);
    }
    if (!scalar) varying[key] = value;
  }
  std::vector<json> out;
  for (const EffectSetting& s : expandSettings(varying, where)) {
    json one = json::object();
    for (const auto& [key, value] : s.knobs) one[key] = value;
    for (const auto& key : scalars) {
      if (v.contains(key)) one[key] = v[key];
    }
    out.push_back(std::move(one));
  }
  return out;
}

AoSettings readAoTruth(const json& v, const std::string& where, bool& heightField) {
  JsonFields f(v, where);
  AoSettings s;
  s.targetStderr = f.number("target_stderr", s.targetStderr);
  s.minSamples = f.integer("min_samples", s.minSamples);
  s.maxSamples = f.integer("max_samples", s.maxSamples);
  s.replicates = f.integer("replicates", s.replicates);
  s.seed = static_cast<std::uint32_t>(f.integer("seed", 0));
  if (f.has("sampler")) s.sampler = parseAoSampler(f.string("sampler"));
  if (f.has("weighting")) s.weighting = parseAoWeighting(f.string("weighting"));
  heightField = f.boolean("heightfield", heightField);
  f.rejectUnknown();
  try {
    s.validate();
  } catch (const Error& e) {
    throw makeError("{}: {}", where, e.what());
  }
  return s;
}

MbSettings readMbTruth(const json& v, const std::string& where) {
  JsonFields f(v, where);
  MbSettings s;
  if (f.has("exposure")) s.exposure = f.number("exposure");
  s.targetStderr = f.number("target_stderr", s.targetStderr);
  s.minSamples = f.integer("min_samples", s.minSamples);
  s.maxSamples = f.integer("max_samples", s.maxSamples);
  s.replicates = f.integer("replicates", s.replicates);
  s.seed = static_cast<std::uint32_t>(f.integer("seed", 0));
  if (f.has("sampler")) s.sampler = parseAoSampler(f.string("sampler"));
  f.rejectUnknown();
  try {
    s.validate();
  } catch (const Error& e) {
    throw makeError("{}: {}", where, e.what());
  }
  return s;
}

}  // namespace

SweepSpec parseSweepSpec(const std::string& text, const fs::path& file) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    throw makeError("{}: malformed JSON: {}", file.string(), e.what());
  }
  JsonFields top(doc, file.string());
  SweepSpec spec;
  spec.name = top.string("name", file.stem().stem().string());
  const json* scenes = top.value("scenes", true);
  if (scenes->is_string() && scenes->get<std::string>() == "builtin") {
    for (const auto& s : builtinScenes()) spec.scenes.push_back(s.name);
  } else if (scenes->is_array() && !scenes->empty()) {
    for (std::size_t i = 0; i < scenes->size(); ++i) {
      const json& entry = (*scenes)[i];
      if (entry.is_object()) {
        // A stress family with parameter axes: every combination is a scene (docs/stability.md).
        for (std::string& name : expandStressScenes(entry, fmt::format("{}[{}]", top.at("scenes"), i))) {
          spec.scenes.push_back(std::move(name));
        }
        continue;
      }
      if (!entry.is_string()) {
        throw makeError("{}[{}]: expected a scene name or path, or a stress family object", top.at("scenes"), i);
      }
      spec.scenes.push_back(entry.get<std::string>());
    }
  } else {
    throw makeError("{}: expected \"builtin\" or a non-empty list of scenes", top.at("scenes"));
  }
  if (top.has("resolution")) {
    const auto r = top.numbers("resolution");
    if (r.size() != 2 || r[0] < 1 || r[1] < 1 || r[0] > 16384 || r[1] > 16384 ||
        r[0] != std::floor(r[0]) || r[1] != std::floor(r[1])) {
      throw makeError("{}: expected [width, height], integers 1..16384", top.at("resolution"));
    }
    spec.resolution = ivec2(static_cast<int>(r[0]), static_cast<int>(r[1]));
  }
  if (const json* truth = top.value("truth")) {
    JsonFields t(*truth, top.at("truth"));
    if (const json* ao = t.value("ao")) {
      spec.aoTruths.clear();
      for (const json& budget : budgetGrid(*ao, t.at("ao"), {"heightfield"})) {
        spec.aoTruths.push_back(readAoTruth(budget, t.at("ao"), spec.heightField));
      }
    }
    if (const json* mb = t.value("motion_blur")) {
      spec.mbTruths.clear();
      for (const json& budget : budgetGrid(*mb, t.at("motion_blur"), {"exposure"})) {
        spec.mbTruths.push_back(readMbTruth(budget, t.at("motion_blur")));
      }
    }
    t.rejectUnknown();
  }
  if (const json* ao = top.value("ao")) spec.ao = expandSettings(*ao, top.at("ao"));
  if (const json* mb = top.value("motion_blur")) spec.motionBlur = expandSettings(*mb, top.at("motion_blur"));
  spec.timingRepeats = top.integer("timing_repeats", spec.timingRepeats);
  if (spec.timingRepeats < 1 || spec.timingRepeats > 100) {
    throw makeError("{}: {} must be in [1, 100] (timed runs per row after a warm-up)",
                    top.at("timing_repeats"), spec.timingRepeats);
  }
  if (const json* stability = top.value("stability")) {
    JsonFields st(*stability, top.at("stability"));
    spec.stability.errorMetric = st.string("error_metric", spec.stability.errorMetric);
    spec.stability.errorGrowth = st.number("error_growth", spec.stability.errorGrowth);
    spec.stability.fpMax = st.number("fp_max", spec.stability.fpMax);
    spec.stability.formatCost = st.number("format_cost", spec.stability.formatCost);
    st.rejectUnknown();
    if (!(spec.stability.errorGrowth >= 0.0) || !(spec.stability.fpMax >= 0.0) || !(spec.stability.formatCost >= 0.0)) {
      throw makeError("{}: error_growth, format_cost and fp_max must be >= 0", top.at("stability"));
    }
  }
  spec.source = doc;
  if (spec.ao.empty() && spec.motionBlur.empty()) {
    throw makeError("{}: no shader settings: give \"ao\" and/or \"motion_blur\"", file.string());
  }
  top.rejectUnknown();
  return spec;
}

SweepSpec loadSweepSpec(const fs::path& file) {
  std::error_code ec;
  if (fs::exists(file, ec) && !fs::is_regular_file(file, ec)) {
    throw makeError("{}: not a regular file (a folder, a FIFO or a device): a sweep spec is a JSON file",
                    file.string());
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw makeError("{}: cannot open sweep spec (file not found?)", file.string());
  std::stringstream text;
  text << in.rdbuf();
  return parseSweepSpec(text.str(), file);
}

SweepSpec defaultRunSpec() {
  // Both tiers of each effect at each scene's own AO radii, and the DX11 tier at fewer and
  // more taps; ground truth to a per-pixel stderr of 0.01.
  return parseSweepSpec(R"({
    "name": "run",
    "scenes": "builtin",
    "resolution": [320, 180],
    "truth": {"ao": {"target_stderr": 0.01, "max_samples": 1024},
              "motion_blur": {"target_stderr": 0.01, "max_samples": 1024}},
    "ao": [{"tier": ["current-gen", "dx11"]}, {"tier": "dx11", "taps": [4, 16]}],
    "motion_blur": [{"tier": ["current-gen", "dx11"]}, {"tier": "dx11", "taps": [5, 15]}]
  })",
                        "fxtruth run");
}

}  // namespace fxt
