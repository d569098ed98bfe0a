#include "pipeline/mb_knobs.h"

#include "core/error.h"
#include "effects/motionblur/motion_blur_knob_table.h"
#include "pipeline/knob_values.h"

namespace fxt {

MotionBlurSettings motionBlurSettingsFrom(const EffectSetting& setting, const std::string& where) {
  const nlohmann::json* tier = setting.knob("tier");
  MotionBlurSettings s = motionBlurTier(tier ? knob::text(*tier, where + ".tier") : "current-gen");
  // radius_unit first: it says what the lengths given beside it mean.
  if (const nlohmann::json* unit = setting.knob("radius_unit")) {
    motionBlurKnobTable().apply(s, "radius_unit", *unit, where + ".radius_unit");
  }
  bool custom = false;
  for (const auto& [key, v] : setting.knobs) {
    if (key == "tier" || key == "radius_unit") continue;
    motionBlurKnobTable().apply(s, key, v, where + "." + key);
    custom = true;
  }
  if (custom || setting.knob("radius_unit")) s.name = setting.label();
  try {
    validate(s);
  } catch (const Error& e) {
    throw makeError("{}: {}", where, e.what());
  }
  return s;
}

}  // namespace fxt
