#include "effects/ao/ao_knob_table.h"

#include "effects/ao/ao_kernel.h"

namespace fxt {

namespace {

using S = AoEffectSettings;

std::int64_t asInt(const KnobValue& v) { return std::get<std::int64_t>(v); }
double asNumber(const KnobValue& v) { return std::get<double>(v); }
bool asBool(const KnobValue& v) { return std::get<bool>(v); }
const std::string& asText(const KnobValue& v) { return std::get<std::string>(v); }

std::optional<double> asOptional(const KnobValue& v) {
  if (std::holds_alternative<std::monostate>(v)) return std::nullopt;
  return asNumber(v);
}
KnobValue ofOptional(const std::optional<double>& v) {
  return v ? KnobValue{*v} : KnobValue{std::monostate{}};
}

template <typename Enum>
std::vector<std::string> namesOf(std::initializer_list<Enum> values, const char* (*nameOf)(Enum)) {
  std::vector<std::string> out;
  for (Enum v : values) out.emplace_back(nameOf(v));
  return out;
}

KnobInfo integer(std::string name, double lo, double hi, std::string unit, std::string help) {
  KnobInfo k;
  k.name = std::move(name), k.kind = KnobKind::Integer, k.min = lo, k.max = hi;
  k.unit = std::move(unit), k.help = std::move(help);
  return k;
}
KnobInfo number(std::string name, double lo, double hi, std::string unit, std::string help) {
  KnobInfo k = integer(std::move(name), lo, hi, std::move(unit), std::move(help));
  k.kind = KnobKind::Number;
  return k;
}
KnobInfo boolean(std::string name, std::string help) {
  KnobInfo k;
  k.name = std::move(name), k.kind = KnobKind::Boolean, k.help = std::move(help);
  return k;
}
KnobInfo choice(std::string name, std::vector<std::string> choices, std::string help) {
  KnobInfo k;
  k.name = std::move(name), k.kind = KnobKind::Choice, k.choices = std::move(choices);
  k.help = std::move(help);
  return k;
}

KnobTable<S> makeTable() {
  std::vector<Knob<S>> knobs;
  knobs.push_back({integer("taps", 1, FXT_AO_MAX_TAPS, "depth reads per pixel",
                           "Depth reads per pixel (even when mirrored)"),
                   [](const S& s) -> KnobValue { return std::int64_t{s.taps}; },
                   [](S& s, const KnobValue& v) { s.taps = static_cast<int>(asInt(v)); }, {}});
  knobs.push_back({boolean("mirrored_taps", "Each spiral position also reads its mirror image through the center"),
                   [](const S& s) -> KnobValue { return s.mirroredTaps; },
                   [](S& s, const KnobValue& v) { s.mirroredTaps = asBool(v); }, {}});
  knobs.push_back({number("radius", 1e-6, 1e6, "world units", "The AO radius r"),
                   [](const S& s) -> KnobValue { return s.radius; },
                   [](S& s, const KnobValue& v) { s.radius = asNumber(v); }, {}});
  {
    KnobInfo k = number("pixel_clamp", 1, 131072, "px", "Longest screen radius of the tap disk");
    k.unsetWord = "none";
    knobs.push_back({k, [](const S& s) { return ofOptional(s.pixelClamp); },
                     [](S& s, const KnobValue& v) { s.pixelClamp = asOptional(v); }, {}});
  }
  {
    KnobInfo k = number("bias", 0, 1, "", "The falloff's bias (auto: the falloff's default)");
    k.maxExclusive = true;
    k.unsetWord = "auto";
    knobs.push_back({k, [](const S& s) { return ofOptional(s.bias); },
                     [](S& s, const KnobValue& v) { s.bias = asOptional(v); },
                     [](const S& s) -> KnobValue { return aoDefaultBias(s.falloff); }});
  }
  knobs.push_back({number("intensity", 0, 1000, "", "V = 1 - intensity * (normalized sum)"),
                   [](const S& s) -> KnobValue { return s.intensity; },
                   [](S& s, const KnobValue& v) { s.intensity = asNumber(v); }, {}});
  {
    KnobInfo k = number("spiral_turns", 0, 1000, "turns",
                        "How often the spiral winds around its center (auto: chosen for the tap count)");
    k.minExclusive = true;
    k.unsetWord = "auto";
    knobs.push_back({k, [](const S& s) { return ofOptional(s.spiralTurns); },
                     [](S& s, const KnobValue& v) { s.spiralTurns = asOptional(v); },
                     [](const S& s) -> KnobValue {
                       return aoSpiralTurns(aoSpiralPositions(s), s.mirroredTaps);
                     }});
  }
  knobs.push_back({boolean("random_rotation", "Rotate the spiral per pixel (a 4 x 4 tile of angles)"),
                   [](const S& s) -> KnobValue { return s.randomRotation; },
                   [](S& s, const KnobValue& v) { s.randomRotation = asBool(v); }, {}});
  knobs.push_back({integer("mip_levels", 1, FXT_AO_MAX_MIP_LEVELS, "levels",
                           "Depth pyramid levels including full resolution (1: full resolution only)"),
                   [](const S& s) -> KnobValue { return std::int64_t{s.mipLevels}; },
                   [](S& s, const KnobValue& v) { s.mipLevels = static_cast<int>(asInt(v)); }, {}});
  knobs.push_back({integer("mip_offset", 0, 10, "log2 px",
                           "SAO's q: a tap ssR px out reads level floor(log2 ssR) - q"),
                   [](const S& s) -> KnobValue { return std::int64_t{s.mipOffsetLog2}; },
                   [](S& s, const KnobValue& v) { s.mipOffsetLog2 = static_cast<int>(asInt(v)); }, {}});
  knobs.push_back({choice("falloff", namesOf({AoFalloff::Seed, AoFalloff::Alchemy, AoFalloff::Sao}, falloffName), "The per-tap obscurance function"),
                   [](const S& s) -> KnobValue { return std::string(falloffName(s.falloff)); },
                   [](S& s, const KnobValue& v) { s.falloff = parseFalloff(asText(v)); }, {}});
  knobs.push_back({choice("normals", namesOf({NormalSource::GBuffer, NormalSource::Depth}, normalSourceName), "Normals from the G-buffer, or derived from depth"),
                   [](const S& s) -> KnobValue { return std::string(normalSourceName(s.normalSource)); },
                   [](S& s, const KnobValue& v) { s.normalSource = parseNormalSource(asText(v)); }, {}});
  knobs.push_back({integer("blur_radius", 0, FXT_AO_MAX_BLUR_RADIUS, "px",
                           "Bilateral blur taps on each side per axis (0: no blur)"),
                   [](const S& s) -> KnobValue { return std::int64_t{s.blurRadius}; },
                   [](S& s, const KnobValue& v) { s.blurRadius = static_cast<int>(asInt(v)); }, {}});
  knobs.push_back({number("blur_depth_sensitivity", 0, 1e6, "",
                          "A blur tap's weight reaches 0 at a depth difference of 1 / this of the center's depth"),
                   [](const S& s) -> KnobValue { return s.blurDepthSensitivity; },
                   [](S& s, const KnobValue& v) { s.blurDepthSensitivity = asNumber(v); }, {}});
  knobs.push_back({choice("depth_format", namesOf({DepthFormat::Linear, DepthFormat::D24, DepthFormat::D32F}, depthFormatName), "Emulated depth buffer format"),
                   [](const S& s) -> KnobValue { return std::string(depthFormatName(s.depthFormat)); },
                   [](S& s, const KnobValue& v) { s.depthFormat = parseDepthFormat(asText(v)); }, {}});
  knobs.push_back({boolean("reversed_z", "Reversed device depth (1 at near; d24 or d32f only)"),
                   [](const S& s) -> KnobValue { return s.reversedZ; },
                   [](S& s, const KnobValue& v) { s.reversedZ = asBool(v); }, {}});
  knobs.push_back({choice("normal_encoding", namesOf({NormalEncoding::Float, NormalEncoding::Oct8}, normalEncodingName), "Emulated normal target"),
                   [](const S& s) -> KnobValue { return std::string(normalEncodingName(s.normalEncoding)); },
                   [](S& s, const KnobValue& v) { s.normalEncoding = parseNormalEncoding(asText(v)); }, {}});
  return KnobTable<S>("ao", std::move(knobs));
}

}  // namespace

const KnobTable<AoEffectSettings>& aoKnobTable() {
  static const KnobTable<AoEffectSettings> table = makeTable();
  return table;
}

}  // namespace fxt
