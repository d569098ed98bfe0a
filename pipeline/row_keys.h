// The exact keys of stored rows: the truth's key, the setting's knob values as bits (through
// the effect's knob table), the timing repeats and every version that can change a number. Two
// settings that differ in any bit of any knob get two keys.
#pragma once

#include <string>

#include "effects/ao/ao_settings.h"
#include "effects/motionblur/motion_blur_settings.h"
#include "pipeline/versions.h"

namespace fxt {

std::string aoRowKey(const std::string& truthKey, const std::string& heightFieldKey,
                     const AoEffectSettings& settings, int timingRepeats, const Versions& versions);
std::string motionBlurRowKey(const std::string& truthKey, const MotionBlurSettings& settings,
                             int timingRepeats, const Versions& versions);

}  // namespace fxt
