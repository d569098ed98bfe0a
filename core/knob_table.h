// One table per effect of its knobs (name, type, unit, range, default, help) and how each reads
// and writes the effect's settings struct: the single source of the CLI flags, the sweep-spec
// names, the CSV columns, range validation, describe() and the exact bits of row keys.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "core/content_hash.h"
#include "core/error.h"

namespace fxt {

enum class KnobKind { Boolean, Integer, Number, Choice };

// A knob's value as a user spells it: unset (the knob's `unsetWord`, "auto" or "none"), or one
// typed value.
using KnobValue = std::variant<std::monostate, bool, std::int64_t, double, std::string>;

struct KnobInfo {
  std::string name;  // snake_case: spec key and CSV column; the CLI flag is --name-with-dashes
  KnobKind kind = KnobKind::Number;
  std::string unit;  // "px", "world units", ... ("" when unitless)
  double min = 0.0;  // Integer and Number: the valid range
  double max = 0.0;
  bool minExclusive = false;
  bool maxExclusive = false;
  std::vector<std::string> choices;  // Choice: the valid names
  std::string unsetWord;             // "auto" or "none" when the knob may be unset; "" otherwise
  std::string help;                  // one line: what it does

  [[nodiscard]] std::string flag() const;       // "--blur-depth-sensitivity"
  [[nodiscard]] std::string rangeText() const;  // "[1, 64] px", "one of seed, alchemy, sao"
};

// Reads a knob from a spec's JSON value or a CLI string; type and range are checked, and errors
// name `where` ("sweep.json: ao[1].taps: expected an integer, got \"8\"").
KnobValue parseKnobJson(const KnobInfo& knob, const nlohmann::json& value, const std::string& where);
KnobValue parseKnobText(const KnobInfo& knob, std::string_view text, const std::string& where);
// Throws fxt::Error "<effect>: <name>: <value> must be in <range>" when out of range.
void checkKnobRange(const KnobInfo& knob, const KnobValue& value, std::string_view effect);
// Exact text: numbers in their shortest round-trip form, so two values that differ in any bit
// print differently; unset as the knob's unset word.
std::string knobValueText(const KnobInfo& knob, const KnobValue& value);
nlohmann::json knobValueJson(const KnobValue& value);  // unset: null
void hashKnobValue(ContentHash& hash, const KnobValue& value);

template <typename Settings>
struct Knob {
  KnobInfo info;
  std::function<KnobValue(const Settings&)> get;
  std::function<void(Settings&, const KnobValue&)> set;  // the value is type- and range-checked
  // The value the effect uses when the knob is unset (the tap count's spiral turns, the
  // falloff's bias); empty when unset has no number (no clamp).
  std::function<KnobValue(const Settings&)> effective;
};

template <typename Settings>
class KnobTable {
 public:
  KnobTable(std::string effect, std::vector<Knob<Settings>> knobs)
      : effect_(std::move(effect)), knobs_(std::move(knobs)) {}

  [[nodiscard]] const std::string& effect() const { return effect_; }
  [[nodiscard]] const std::vector<Knob<Settings>>& knobs() const { return knobs_; }

  [[nodiscard]] const Knob<Settings>* find(std::string_view name) const {
    for (const auto& k : knobs_) {
      if (k.info.name == name) return &k;
    }
    return nullptr;
  }
  // Throws fxt::Error naming `where` and listing every knob when `name` is not one.
  [[nodiscard]] const Knob<Settings>& at(std::string_view name, const std::string& where) const {
    if (const auto* k = find(name)) return *k;
    std::string names;
    for (const auto& k : knobs_) names += (names.empty() ? "" : ", ") + k.info.name;
    throw makeError("{}: unknown {} knob '{}' (knobs: tier, {})", where, effect_, name, names);
  }

  void apply(Settings& s, std::string_view name, const nlohmann::json& value, const std::string& where) const {
    const auto& k = at(name, where);
    k.set(s, parseKnobJson(k.info, value, where));
  }
  void applyText(Settings& s, std::string_view name, std::string_view text, const std::string& where) const {
    const auto& k = at(name, where);
    k.set(s, parseKnobText(k.info, text, where));
  }

  // Every knob's value in its range (cross-knob rules are the effect's validate()).
  void checkRanges(const Settings& s) const {
    for (const auto& k : knobs_) checkKnobRange(k.info, k.get(s), effect_);
  }

  // "taps=9 mirrored_taps=false radius=0.5 pixel_clamp=none ...", exact.
  [[nodiscard]] std::string describe(const Settings& s) const {
    std::string out;
    for (const auto& k : knobs_) out += (out.empty() ? "" : " ") + k.info.name + "=" + knobValueText(k.info, k.get(s));
    return out;
  }

  // The name and exact bits of every knob, in table order.
  void hash(ContentHash& h, const Settings& s) const {
    h.text(effect_);
    for (const auto& k : knobs_) {
      h.text(k.info.name);
      hashKnobValue(h, k.get(s));
    }
  }

  [[nodiscard]] std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& k : knobs_) out.push_back(k.info.name);
    return out;
  }

 private:
  std::string effect_;
  std::vector<Knob<Settings>> knobs_;
};

}  // namespace fxt
