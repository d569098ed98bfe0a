// A sweep's AO shader setting (knob names as in the CLI, snake_case) as AoEffectSettings: the
// tier's preset with each given knob applied. Unknown knobs and bad values are errors that
// name the knob.
#pragma once

#include <string>

#include "effects/ao/ao_settings.h"
#include "pipeline/setting_grid.h"

namespace fxt {

// Knobs: tier, taps, mirrored_taps, radius, pixel_clamp (a number, or false for none), bias,
// intensity, spiral_turns, random_rotation, mip_levels, mip_offset, falloff, normals,
// blur_radius, blur_depth_sensitivity, depth_format, reversed_z, normal_encoding.
// `defaultRadius` applies when the setting gives no radius (the scene's own).
AoEffectSettings aoSettingsFrom(const EffectSetting& setting, double defaultRadius,
                                const std::string& where);

}  // namespace fxt
