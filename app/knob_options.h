// A knob table (core/knob_table.h) as CLI flags: every knob is `--name-with-dashes VALUE` with
// its range and unit in the help, so the shade verbs and sweep specs spell every knob alike.
#pragma once

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/knob_table.h"

namespace fxt::app {

// The knobs given on the command line, in order: (knob name, text).
using GivenKnobs = std::vector<std::pair<std::string, std::string>>;

template <typename Settings>
void addKnobOptions(CLI::App* cmd, const KnobTable<Settings>& table, const std::shared_ptr<GivenKnobs>& given) {
  for (const auto& k : table.knobs()) {
    const std::string name = k.info.name;
    cmd->add_option_function<std::string>(
           k.info.flag(), [given, name](const std::string& v) { given->emplace_back(name, v); },
           fmt::format("{}: {} (default: the tier's)", k.info.help, k.info.rangeText()))
        ->type_name(k.info.kind == KnobKind::Boolean ? "BOOL" : k.info.kind == KnobKind::Choice ? "NAME" : "NUMBER");
  }
}

// The tier's preset with each given knob applied; the name becomes the sweep's label of the
// same setting ("dx11 taps=16"). Throws fxt::Error naming the flag.
template <typename Settings>
Settings settingsFromKnobs(const KnobTable<Settings>& table, Settings s, const std::string& tier,
                           const GivenKnobs& given) {
  std::string label = tier;
  for (const auto& [name, text] : given) {
    const auto& k = table.at(name, "--" + name);
    table.applyText(s, name, text, k.info.flag());
    label += " " + name + "=" + text;
  }
  if (!given.empty()) s.name = label;
  return s;
}

}  // namespace fxt::app
