#include "effects/motionblur/motion_blur_knob_table.h"

#include <cmath>

namespace fxt {

namespace {

using S = MotionBlurSettings;

template <typename Enum>
std::vector<std::string> namesOf(std::initializer_list<Enum> values, const char* (*nameOf)(Enum)) {
  std::vector<std::string> out;
  for (Enum v : values) out.emplace_back(nameOf(v));
  return out;
}

KnobInfo info(std::string name, KnobKind kind, double lo, double hi, std::string unit, std::string help) {
  KnobInfo k;
  k.name = std::move(name), k.kind = kind, k.min = lo, k.max = hi;
  k.unit = std::move(unit), k.help = std::move(help);
  return k;
}
KnobInfo flagInfo(std::string name, std::string help) {
  return info(std::move(name), KnobKind::Boolean, 0, 0, "", std::move(help));
}
KnobInfo choiceInfo(std::string name, std::vector<std::string> choices, std::string help) {
  KnobInfo k = info(std::move(name), KnobKind::Choice, 0, 0, "", std::move(help));
  k.choices = std::move(choices);
  return k;
}

KnobTable<S> makeTable() {
  std::vector<Knob<S>> knobs;
  knobs.push_back({info("taps", KnobKind::Integer, 3, 63, "taps", "Taps per pixel including the center (odd)"),
                   [](const S& s) -> KnobValue { return std::int64_t{s.taps}; },
                   [](S& s, const KnobValue& v) { s.taps = static_cast<int>(std::get<std::int64_t>(v)); }, {}});
  {
    KnobInfo k = info("max_radius", KnobKind::Number, 0, 16384, "radius_unit",
                      "Longest blur (half-exposure displacement); velocities are clamped to it");
    k.minExclusive = true;
    knobs.push_back({k, [](const S& s) -> KnobValue { return s.maxRadius.value; },
                     [](S& s, const KnobValue& v) { s.maxRadius.value = std::get<double>(v); }, {}});
  }
  {
    KnobInfo k = info("tile_size", KnobKind::Number, 0, 16384, "radius_unit",
                      "TileMax tile side (auto: the max radius, rounded up to whole pixels)");
    k.minExclusive = true;
    k.unsetWord = "auto";
    knobs.push_back({k,
                     [](const S& s) -> KnobValue {
                       return s.tileSize ? KnobValue{s.tileSize->value} : KnobValue{std::monostate{}};
                     },
                     [](S& s, const KnobValue& v) {
                       if (std::holds_alternative<std::monostate>(v)) {
                         s.tileSize.reset();
                       } else {
                         s.tileSize = ScreenLength{std::get<double>(v), s.maxRadius.unit};
                       }
                     },
                     [](const S& s) -> KnobValue { return s.maxRadius.value; }});
  }
  knobs.push_back({choiceInfo("radius_unit", namesOf({ScreenUnit::Pixels, ScreenUnit::ImageHeight}, unitName),
                              "Unit of max_radius and tile_size: pixels or fractions of the image height"),
                   [](const S& s) -> KnobValue { return std::string(unitName(s.maxRadius.unit)); },
                   [](S& s, const KnobValue& v) {
                     s.maxRadius.unit = parseUnit(std::get<std::string>(v));
                     if (s.tileSize) s.tileSize->unit = s.maxRadius.unit;
                   },
                   {}});
  knobs.push_back({choiceInfo("jitter",
                              namesOf({JitterPattern::None, JitterPattern::Checkerboard, JitterPattern::Random4x4},
                                      jitterName),
                              "Per-pixel tap offsets"),
                   [](const S& s) -> KnobValue { return std::string(jitterName(s.jitter)); },
                   [](S& s, const KnobValue& v) { s.jitter = parseJitter(std::get<std::string>(v)); }, {}});
  knobs.push_back({info("soft_depth_extent", KnobKind::Number, 1e-9, 1e9, "depth units",
                        "Depth difference over which a tap ramps from in front to behind"),
                   [](const S& s) -> KnobValue { return s.softDepthExtent; },
                   [](S& s, const KnobValue& v) { s.softDepthExtent = std::get<double>(v); }, {}});
  {
    KnobInfo k = info("center_weight", KnobKind::Number, 0, 1e6, "",
                      "The center tap weighs center_weight / max(|v_C|, 1/2 px); higher: thinner blur");
    k.minExclusive = true;
    knobs.push_back({k, [](const S& s) -> KnobValue { return s.centerWeight; },
                     [](S& s, const KnobValue& v) { s.centerWeight = std::get<double>(v); }, {}});
  }
  knobs.push_back({choiceInfo("velocity_encoding",
                              namesOf({VelocityEncoding::Float, VelocityEncoding::Unorm16, VelocityEncoding::Unorm8},
                                      encodingName),
                              "Quantization of the 0..1 velocity encode"),
                   [](const S& s) -> KnobValue { return std::string(encodingName(s.velocityEncoding)); },
                   [](S& s, const KnobValue& v) { s.velocityEncoding = parseEncoding(std::get<std::string>(v)); },
                   {}});
  knobs.push_back({flagInfo("branch_on_velocity", "Skip the gather where the neighborhood moves <= 1/2 px"),
                   [](const S& s) -> KnobValue { return s.branchOnVelocity; },
                   [](S& s, const KnobValue& v) { s.branchOnVelocity = std::get<bool>(v); }, {}});
  knobs.push_back({flagInfo("alternate_velocities", "Every other tap along v_C instead of v_N"),
                   [](const S& s) -> KnobValue { return s.alternateVelocities; },
                   [](S& s, const KnobValue& v) { s.alternateVelocities = std::get<bool>(v); }, {}});
  return KnobTable<S>("motion_blur", std::move(knobs));
}

}  // namespace

const KnobTable<MotionBlurSettings>& motionBlurKnobTable() {
  static const KnobTable<MotionBlurSettings> table = makeTable();
  return table;
}

}  // namespace fxt
