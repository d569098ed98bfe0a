#include "effects/ao/ao_settings.h"

#include <fmt/format.h>


#include "core/error.h"
#include "effects/ao/ao_knob_table.h"

namespace fxt {

static_assert(FXT_AO_DEFAULT_DEPTH_MAPPING == FXT_AO_DEPTH_LINEAR,
              "AoEffectSettings defaults to linear depth (no emulation)");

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
  aoKnobTable().checkRanges(s);
  if (s.mirroredTaps && s.taps % 2 != 0) {
    throw makeError("ao: taps: {} must be even with mirrored_taps (each spiral position reads "
                    "itself and its mirror image)",
                    s.taps);
  }
  if (s.reversedZ && s.depthFormat == DepthFormat::Linear) {
    throw makeError("ao: reversed_z needs a device depth_format (d24 or d32f); the depth format "
                    "is linear");
  }
}

std::string describe(const AoEffectSettings& s) { return s.name + ": " + aoKnobTable().describe(s); }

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
