#include "pipeline/ao_knobs.h"

#include "core/error.h"
#include "pipeline/knob_values.h"

namespace fxt {

using nlohmann::json;

using knob::flag;
using knob::integer;
using knob::number;
using knob::text;

AoEffectSettings aoSettingsFrom(const EffectSetting& setting, double defaultRadius,
                                const std::string& where) {
  const json* tier = setting.knob("tier");
  AoEffectSettings s = aoTier(tier ? text(*tier, where + ".tier") : "current-gen");
  s.radius = defaultRadius;
  bool custom = false;
  for (const auto& [key, v] : setting.knobs) {
    const std::string at = where + "." + key;
    if (key == "tier") continue;
    if (key == "radius") {
      s.radius = number(v, at);  // a coordinate of the sweep, not a change of the tier
      continue;
    }
    custom = true;
    if (key == "taps") {
      s.taps = integer(v, at);
    } else if (key == "mirrored_taps") {
      s.mirroredTaps = flag(v, at);
    } else if (key == "pixel_clamp") {
      if (v.is_boolean() && !v.get<bool>()) {
        s.pixelClamp.reset();
      } else {
        s.pixelClamp = number(v, at);
      }
    } else if (key == "bias") {
      s.bias = number(v, at);
    } else if (key == "intensity") {
      s.intensity = number(v, at);
    } else if (key == "spiral_turns") {
      s.spiralTurns = number(v, at);
    } else if (key == "random_rotation") {
      s.randomRotation = flag(v, at);
    } else if (key == "mip_levels") {
      s.mipLevels = integer(v, at);
    } else if (key == "mip_offset") {
      s.mipOffsetLog2 = integer(v, at);
    } else if (key == "falloff") {
      s.falloff = parseFalloff(text(v, at));
    } else if (key == "normals") {
      s.normalSource = parseNormalSource(text(v, at));
    } else if (key == "blur_radius") {
      s.blurRadius = integer(v, at);
    } else if (key == "blur_depth_sensitivity") {
      s.blurDepthSensitivity = number(v, at);
    } else if (key == "depth_format") {
      s.depthFormat = parseDepthFormat(text(v, at));
    } else if (key == "reversed_z") {
      s.reversedZ = flag(v, at);
    } else if (key == "normal_encoding") {
      s.normalEncoding = parseNormalEncoding(text(v, at));
    } else {
      throw makeError(
          "{}: unknown AO knob (tier, taps, mirrored_taps, radius, pixel_clamp, bias, intensity, "
          "spiral_turns, random_rotation, mip_levels, mip_offset, falloff, normals, blur_radius, "
          "blur_depth_sensitivity, depth_format, reversed_z, normal_encoding)",
          at);
    }
  }
  if (custom) {
    EffectSetting withoutRadius;
    for (const auto& k : setting.knobs) {
      if (k.first != "radius") withoutRadius.knobs.push_back(k);
    }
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
