#include "pipeline/sweep_spec.h"

#include <fstream>
#include <sstream>

#include "core/error.h"
#include "scenes/json_fields.h"
#include "scenes/scene_library.h"

namespace fxt {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

void readAoTruth(const json& v, const std::string& where, SweepSpec& spec) {
  JsonFields f(v, where);
  AoSettings& s = spec.aoTruth;
  s.targetStderr = f.number("target_stderr", s.targetStderr);
  s.minSamples = f.integer("min_samples", s.minSamples);
  s.maxSamples = f.integer("max_samples", s.maxSamples);
  s.replicates = f.integer("replicates", s.replicates);
  s.seed = static_cast<std::uint32_t>(f.integer("seed", 0));
  if (f.has("sampler")) s.sampler = parseAoSampler(f.string("sampler"));
  if (f.has("weighting")) s.weighting = parseAoWeighting(f.string("weighting"));
  spec.heightField = f.boolean("heightfield", spec.heightField);
  f.rejectUnknown();
  try {
    s.validate();
  } catch (const Error& e) {
    throw makeError("{}: {}", where, e.what());
  }
}

void readMbTruth(const json& v, const std::string& where, SweepSpec& spec) {
  JsonFields f(v, where);
  MbSettings& s = spec.mbTruth;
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
      if (!(*scenes)[i].is_string()) throw makeError("{}[{}]: expected a scene name or path", top.at("scenes"), i);
      spec.scenes.push_back((*scenes)[i].get<std::string>());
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
    if (const json* ao = t.value("ao")) readAoTruth(*ao, t.at("ao"), spec);
    if (const json* mb = t.value("motion_blur")) readMbTruth(*mb, t.at("motion_blur"), spec);
    t.rejectUnknown();
  }
  if (const json* ao = top.value("ao")) spec.ao = expandSettings(*ao, top.at("ao"));
  if (const json* mb = top.value("motion_blur")) spec.motionBlur = expandSettings(*mb, top.at("motion_blur"));
  if (spec.ao.empty() && spec.motionBlur.empty()) {
    throw makeError("{}: no shader settings: give \"ao\" and/or \"motion_blur\"", file.string());
  }
  top.rejectUnknown();
  return spec;
}

SweepSpec loadSweepSpec(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw makeError("{}: cannot open sweep spec (file not found?)", file.string());
  std::stringstream text;
  text << in.rdbuf();
  return parseSweepSpec(text.str(), file);
}

SweepSpec defaultRunSpec() {
  SweepSpec spec;
  spec.name = "run";
  for (const auto& s : builtinScenes()) spec.scenes.push_back(s.name);
  spec.resolution = ivec2(320, 180);
  spec.aoTruth.targetStderr = 0.01;
  spec.aoTruth.maxSamples = 1024;
  spec.mbTruth.targetStderr = 0.01;
  spec.mbTruth.maxSamples = 1024;
  spec.motionBlur = expandSettings(json::parse(R"([
      {"tier": ["current-gen", "dx11"]},
      {"tier": "dx11", "taps": [5, 15]}])"),
                                   "fxtruth run: motion_blur");
  // Both tiers at each scene's own radii, and the DX11 gather at fewer and more taps.
  spec.ao = expandSettings(json::parse(R"([
      {"tier": ["current-gen", "dx11"]},
      {"tier": "dx11", "taps": [4, 16]}])"),
                           "fxtruth run: ao");
  return spec;
}

}  // namespace fxt
