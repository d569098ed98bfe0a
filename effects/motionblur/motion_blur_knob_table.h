// The motion blur's knob table: every field of MotionBlurSettings by its one name, type, unit,
// range and help. The CLI flags, sweep specs, result columns, validation, describe() and the
// row keys all read it (core/knob_table.h).
#pragma once

#include "core/knob_table.h"
#include "effects/motionblur/motion_blur_settings.h"

namespace fxt {

[[nodiscard]] const KnobTable<MotionBlurSettings>& motionBlurKnobTable();

}  // namespace fxt
