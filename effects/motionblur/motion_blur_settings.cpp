#include "effects/motionblur/motion_blur_settings.h"

#include <fmt/format.h>

#include <cmath>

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

std::string lengthText(const ScreenLength& l) {
  return l.unit == ScreenUnit::Pixels ? fmt::format("{:g} px", l.value)
                                      : fmt::format("{:g} of the image height", l.value);
}

void requireFinite(std::string_view field, double value) {
  if (!std::isfinite(value))
    throw makeError("motion blur: {}: {} is not a finite number", field, value);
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
  if (s.taps < 3 || s.taps > 63 || s.taps % 2 == 0) {
    throw makeError(
        "motion blur: taps: {} must be odd and in 3..63 (taps count the center, "
        "with as many on each side)",
        s.taps);
  }
  requireFinite("max radius", s.maxRadius.value);
  if (s.maxRadius.value <= 0.0) {
    throw makeError("motion blur: max radius: {} must be positive", lengthText(s.maxRadius));
  }
  if (s.tileSize) {
    requireFinite("tile size", s.tileSize->value);
    if (s.tileSize->value <= 0.0) {
      throw makeError("motion blur: tile size: {} must be positive", lengthText(*s.tileSize));
    }
  }
  requireFinite("soft depth extent", s.softDepthExtent);
  if (s.softDepthExtent < 1e-9 || s.softDepthExtent > 1e9) {
    throw makeError("motion blur: soft depth extent: {:g} must be in [1e-9, 1e9] depth units",
                    s.softDepthExtent);
  }
  requireFinite("center weight", s.centerWeight);
  if (s.centerWeight <= 0.0 || s.centerWeight > 1e6) {
    throw makeError("motion blur: center weight: {:g} must be in (0, 1e6]", s.centerWeight);
  }
}

std::string describe(const MotionBlurSettings& s) {
  return fmt::format(
      "{}: taps {}, max radius {}, tile {}, jitter {}, soft depth extent {:g}, center weight {:g}, "
      "velocity {}, branch on velocity {}, alternate v_C/v_N {}",
      s.name, s.taps, lengthText(s.maxRadius),
      s.tileSize ? lengthText(*s.tileSize) : "= max radius", jitterName(s.jitter),
      s.softDepthExtent, s.centerWeight, encodingName(s.velocityEncoding),
      s.branchOnVelocity ? "on" : "off", s.alternateVelocities ? "on" : "off");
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
