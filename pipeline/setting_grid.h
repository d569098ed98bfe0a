// Effect settings of a sweep as data: a list of objects whose values are knobs ("tier",
// "taps", ...); a knob given as an array expands the object into the grid of every
// combination (knobs in key order, as JSON objects are unordered; the last key varies
// fastest). Each expanded setting has a readable label.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <utility>
#include <vector>

namespace fxt {

struct EffectSetting {
  std::vector<std::pair<std::string, nlohmann::json>> knobs;  // scalar values, in key order

  [[nodiscard]] const nlohmann::json* knob(const std::string& name) const;
  // "dx11 taps=16 radius=0.5": the tier first, then every other knob.
  [[nodiscard]] std::string label() const;
};

// `settings` is an array of objects (or one object). `where` names it in errors
// ("sweep.json: ao[1].taps: expected a number or an array of them").
std::vector<EffectSetting> expandSettings(const nlohmann::json& settings, const std::string& where);

}  // namespace fxt
