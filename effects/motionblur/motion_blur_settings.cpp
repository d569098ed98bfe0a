#include "effects/motionblur/motion_blur_settings.h"

#include <fmt/format.h>

#include <cmath>

#include "core/error.h"
#include "effects/motionblur/motion_blur_knob_table.h"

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

}  // namespace

const MotionBlurSettings& motionBlurTier(std::string_view name) {
  if (name == kMotionBlurCurrentGen.name) return kMotionBlurCurrentGen;
  if (name == kMotionBlurDx11.name) return kMotionBlurDx11;
  throw makeError("motion blur tier '{}': expected one of {}", name,
                  fmt::join(motionBlurTierNames(), ", "));
}

std::vector<std::string> motionBlurTierNames() {
  return {kMotionBlurCurrentGen.name, kMotionBlurDx11.name};
}

void validate(const MotionBlurSettings& s) {
  motionBlurKnobTable().checkRanges(s);
  if (s.taps % 2 == 0) {
    throw makeError(
        "motion_blur: taps: {} must be odd (taps count the center, with as many on each side)", s.taps);
  }
  if (s.tileSize && s.tileSize->unit != s.maxRadius.unit) {
    throw makeError("motion_blur: tile_size and max_radius must share one radius_unit");
  }
}

std::string describe(const MotionBlurSettings& s) {
  return s.name + ": " + motionBlurKnobTable().describe(s);
}

const char* jitterName(JitterPattern jitter) {
  switch (jitter) {
    case JitterPattern::None:
      return "none";
    case JitterPattern::Checkerboard:
      return "checkerboard";
    case JitterPattern::Random4x4:
      return "random-4x4";
  }
  return "?";
}

const char* encodingName(VelocityEncoding encoding) {
  switch (encoding) {
    case VelocityEncoding::Float:
      return "float";
    case VelocityEncoding::Unorm16:
      return "unorm16";
    case VelocityEncoding::Unorm8:
      return "unorm8";
  }
  return "?";
}

const char* unitName(ScreenUnit unit) { return unit == ScreenUnit::Pixels ? "px" : "height"; }

JitterPattern parseJitter(std::string_view name) {
  constexpr JitterPattern all[] = {JitterPattern::None, JitterPattern::Checkerboard,
                                   JitterPattern::Random4x4};
  return parseName("jitter", name, all, jitterName);
}

VelocityEncoding parseEncoding(std::string_view name) {
  constexpr VelocityEncoding all[] = {VelocityEncoding::Float, VelocityEncoding::Unorm16,
                                      VelocityEncoding::Unorm8};
  return parseName("velocity encoding", name, all, encodingName);
}

ScreenUnit parseUnit(std::string_view name) {
  constexpr ScreenUnit all[] = {ScreenUnit::Pixels, ScreenUnit::ImageHeight};
  return parseName("radius unit", name, all, unitName);
}

}  // namespace fxt
