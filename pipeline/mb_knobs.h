// A sweep's motion-blur setting as MotionBlurSettings: the tier's preset with each given knob
// applied through the motion-blur knob table (effects/motionblur/motion_blur_knob_table.h: the
// one name of every knob). Unknown knobs and bad values are errors that name the knob.
#pragma once

#include <string>

#include "effects/motionblur/motion_blur_settings.h"
#include "pipeline/setting_grid.h"

namespace fxt {

MotionBlurSettings motionBlurSettingsFrom(const EffectSetting& setting, const std::string& where);

}  // namespace fxt
