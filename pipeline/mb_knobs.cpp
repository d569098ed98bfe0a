#include "pipeline/mb_knobs.h"

#include "core/error.h"
#include "pipeline/knob_values.h"

namespace fxt {

using nlohmann::json;

using knob::flag;
using knob::integer;
using knob::number;
using knob::text;

MotionBlurSettings motionBlurSettingsFrom(const EffectSetting& setting, const std::string& where) {
  const json* tier = setting.knob("tier");
  MotionBlurSettings s = motionBlurTier(tier ? text(*tier, where + ".tier") : "current-gen");
  const json* unitKnob = setting.knob("radius_unit");
  const ScreenUnit unit = unitKnob ? parseUnit(text(*unitKnob, where + ".radius_unit")) : ScreenUnit::Pixels;
  bool custom = false;
  for (const auto& [key, v] : setting.knobs) {
    const std::string at = where + "." + key;
    if (key == "tier" || key == "radius_unit") continue;
    custom = true;
    if (key == "taps") {
      s.taps = integer(v, at);
    } else if (key == "max_radius") {
      s.maxRadius = {number(v, at), unit};
    } else if (key == "tile_size") {
      s.tileSize = ScreenLength{number(v, at), unit};
    } else if (key == "jitter") {
      s.jitter = parseJitter(text(v, at));
    } else if (key == "soft_depth_extent") {
      s.softDepthExtent = number(v, at);
    } else if (key == "center_weight") {
      s.centerWeight = number(v, at);
    } else if (key == "velocity_encoding") {
      s.velocityEncoding = parseEncoding(text(v, at));
    } else if (key == "branch_on_velocity") {
      s.branchOnVelocity = flag(v, at);
    } else if (key == "alternate_velocities") {
      s.alternateVelocities = flag(v, at);
    } else {
      throw makeError(
          "{}: unknown motion-blur knob (tier, taps, max_radius, tile_size, radius_unit, jitter, "
          "soft_depth_extent, center_weight, velocity_encoding, branch_on_velocity, "
          "alternate_velocities)",
          at);
    }
  }
  if (custom) s.name = setting.label();
  try {
    validate(s);
  } catch (const Error& e) {
    throw makeError("{}: {}", where, e.what());
  }
  return s;
}

}  // namespace fxt
