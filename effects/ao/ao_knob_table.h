// The AO effect's knob table: every field of AoEffectSettings by its one name, type, unit,
// range and help. The CLI flags, sweep specs, result columns, validation, describe() and the
// row keys all read it (core/knob_table.h).
#pragma once

#include "core/knob_table.h"
#include "effects/ao/ao_settings.h"

namespace fxt {

[[nodiscard]] const KnobTable<AoEffectSettings>& aoKnobTable();

}  // namespace fxt
