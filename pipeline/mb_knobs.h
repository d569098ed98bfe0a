// A sweep's motion-blur setting (knob names as in the CLI, snake_case) as MotionBlurSettings:
// the tier's preset with each given knob applied. Unknown knobs and bad values are errors
// that name the knob.
#pragma once

#include <string>

#include "effects/motionblur/motion_blur_settings.h"
#include "pipeline/setting_grid.h"

namespace fxt {

// Knobs: tier, taps, max_radius, tile_size, radius_unit (px | height), jitter,
// soft_depth_extent, center_weight, velocity_encoding, branch_on_velocity, alternate_velocities.
MotionBlurSettings motionBlurSettingsFrom(const EffectSetting& setting, const std::string& where);

}  // namespace fxt
