#include "effects/ao/ao_settings.h"

#include <fmt/format.h>


#include "core/error.h"

namespace fxt {

namespace {

template <typename Enum, std::size_t N>
Enum parseName(std::string_view what, std::string_view name, const Enum (&values)[N],
               const char* (*nameOf)(Enum)) {
  std::vector<std::string> names;
  for (Enum v : values) {
    if (name == nameOf(v)) return v;
    names.emplace_back(nameOf(v));
  }
  throw makeError("{} '{}': expected one of {}", what, name, fmt::join(names, ", "));
}

// NaN fails every comparison, so `!(lo <= v && v <= hi)` also rejects it.
void requireIn(std::string_view field, double value, double lo, double hi, std::string_view unit) {
  if (!(value >= lo && value <= hi)) {
    throw makeError("ao: {}: {:g} must be in [{:g}, {:g}]{}", field, value, lo, hi, unit);
  }
}

void requireIn(std::string_view field, int value, int lo, int hi, std::string_view unit) {
  if (value < lo || value > hi) {
    throw makeError("ao: {}: {} must be in [{}, {}]{}", field, value, lo, hi, unit);
  }
}

}  // namespace

const AoEffectSettings& aoTier(std::string_view name) {
  if (name == kAoCurrentGen.name) return kAoCurrentGen;
  if (name == kAoDx11.name) return kAoDx11;
  throw makeError("ao tier '{}': expected one of {}", name, fmt::join(aoTierNames(), ", "));
}

std::vector<std::string> aoTierNames() { return {kAoCurrentGen.name, kAoDx11.name}; }

double aoDefaultBias(AoFalloff falloff) {
  switch (falloff) {
    case AoFalloff::Seed: return 0.05;
    case AoFalloff::Alchemy: return 0.001;
    case AoFalloff::Sao: return 0.01;
  }
  return 0.0;
}

double aoBias(const AoEffectSettings& s) { return s.bias ? *s.bias : aoDefaultBias(s.falloff); }

void validate(const AoEffectSettings& s) {
  requireIn("taps", s.taps, 1, 64, " depth reads per pixel");
  if (s.mirroredTaps && s.taps % 2 != 0) {
    throw makeError("ao: taps: {} must be even with mirrored taps (each spiral position reads "
                    "itself and its mirror image)",
                    s.taps);
  }
  requireIn("radius", s.radius, 1e-6, 1e6, " world units");
  if (s.pixelClamp) requireIn("pixel clamp", *s.pixelClamp, 1.0, 131072.0, " px");
  if (s.bias) {
    if (!(*s.bias >= 0.0 && *s.bias < 1.0)) {
      throw makeError("ao: bias: {:g} must be in [0, 1)", *s.bias);
    }
  }
  requireIn("intensity", s.intensity, 0.0, 1000.0, "");
  if (s.spiralTurns && !(*s.spiralTurns > 0.0 && *s.spiralTurns <= 1000.0)) {
    throw makeError("ao: spiral turns: {:g} must be in (0, 1000]", *s.spiralTurns);
  }
  requireIn("mip levels", s.mipLevels, 1, 16, " (1: full resolution only)");
  requireIn("mip offset log2", s.mipOffsetLog2, 0, 10, " (log2 px)");
  requireIn("blur radius", s.blurRadius, 0, 16, " px (0: no blur)");
  requireIn("blur depth sensitivity", s.blurDepthSensitivity, 0.0, 1e6, "");
  if (s.reversedZ && s.depthFormat == DepthFormat::Linear) {
    throw makeError("ao: reversed z needs a device depth format (d24 or d32f); the depth format "
                    "is linear");
  }
}

std::string describe(const AoEffectSettings& s) {
  return fmt::format(
      "{}: taps {}{}, radius {:g}, pixel clamp {}, falloff {}, bias {:g}, intensity {:g}, spiral "
      "turns {}, rotation {}, mip levels {} (q {}), normals {}, blur radius {} px, blur depth "
      "sensitivity {:g}, depth {}{}, normal encoding {}",
      s.name, s.taps, s.mirroredTaps ? " (mirrored)" : "", s.radius,
      s.pixelClamp ? fmt::format("{:g} px", *s.pixelClamp) : "none", falloffName(s.falloff),
      aoBias(s), s.intensity, s.spiralTurns ? fmt::format("{:g}", *s.spiralTurns) : "auto",
      s.randomRotation ? "on" : "off", s.mipLevels, s.mipOffsetLog2,
      normalSourceName(s.normalSource), s.blurRadius, s.blurDepthSensitivity,
      depthFormatName(s.depthFormat), s.reversedZ ? " reversed-z" : "",
      normalEncodingName(s.normalEncoding));
}

const char* falloffName(AoFalloff falloff) {
  switch (falloff) {
    case AoFalloff::Seed: return "seed";
    case AoFalloff::Alchemy: return "alchemy";
    case AoFalloff::Sao: return "sao";
  }
  return "?";
}

const char* normalSourceName(NormalSource source) {
  return source == NormalSource::GBuffer ? "gbuffer" : "depth";
}

const char* depthFormatName(DepthFormat format) {
  switch (format) {
    case DepthFormat::Linear: return "linear";
    case DepthFormat::D24: return "d24";
    case DepthFormat::D32F: return "d32f";
  }
  return "?";
}

const char* normalEncodingName(NormalEncoding encoding) {
  return encoding == NormalEncoding::Float ? "float" : "oct8";
}

AoFalloff parseFalloff(std::string_view name) {
  constexpr AoFalloff all[] = {AoFalloff::Seed, AoFalloff::Alchemy, AoFalloff::Sao};
  return parseName("ao falloff", name, all, falloffName);
}

NormalSource parseNormalSource(std::string_view name) {
  constexpr NormalSource all[] = {NormalSource::GBuffer, NormalSource::Depth};
  return parseName("ao normal source", name, all, normalSourceName);
}

DepthFormat parseDepthFormat(std::string_view name) {
  constexpr DepthFormat all[] = {DepthFormat::Linear, DepthFormat::D24, DepthFormat::D32F};
  return parseName("ao depth format", name, all, depthFormatName);
}

NormalEncoding parseNormalEncoding(std::string_view name) {
  constexpr NormalEncoding all[] = {NormalEncoding::Float, NormalEncoding::Oct8};
  return parseName("ao normal encoding", name, all, normalEncodingName);
}

}  // namespace fxt
