// A sweep's AO shader setting as AoEffectSettings: the tier's preset with each given knob
// applied through the AO knob table (effects/ao/ao_knob_table.h: the one name of every knob).
// Unknown knobs and bad values are errors that name the knob.
#pragma once

#include <string>

#include "effects/ao/ao_settings.h"
#include "pipeline/setting_grid.h"

namespace fxt {

// `defaultRadius` applies when the setting gives no radius (the scene's own).
AoEffectSettings aoSettingsFrom(const EffectSetting& setting, double defaultRadius,
                                const std::string& where);

}  // namespace fxt
