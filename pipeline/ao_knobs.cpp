#include "pipeline/ao_knobs.h"

#include "core/error.h"
#include "effects/ao/ao_knob_table.h"
#include "pipeline/knob_values.h"

namespace fxt {

AoEffectSettings aoSettingsFrom(const EffectSetting& setting, double defaultRadius,
                                const std::string& where) {
  const nlohmann::json* tier = setting.knob("tier");
  AoEffectSettings s = aoTier(tier ? knob::text(*tier, where + ".tier") : "current-gen");
  s.radius = defaultRadius;
  EffectSetting withoutRadius;
  for (const auto& [key, v] : setting.knobs) {
    if (key == "tier") continue;
    aoKnobTable().apply(s, key, v, where + "." + key);
    // The radius is a coordinate of the sweep (it picks the truth), not a change of the tier.
    if (key != "radius") withoutRadius.knobs.emplace_back(key, v);
  }
  if (!withoutRadius.knobs.empty()) {
    if (tier) withoutRadius.knobs.insert(withoutRadius.knobs.begin(), {"tier", *tier});
    s.name = withoutRadius.label();
  }
  try {
    validate(s);
  } catch (const Error& e) {
    throw makeError("{}: {}", where, e.what());
  }
  return s;
}

}  // namespace fxt
