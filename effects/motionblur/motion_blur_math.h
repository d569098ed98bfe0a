// The C++ twin of shaders/motionblur/motion_blur_common.glsl: the same functions, the same
// names, the same order of operations, on float or double. Edit the two together.
#pragma once

#include <algorithm>
#include <cmath>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "effects/motionblur/motion_blur_params.h"

namespace fxt::mbmath {

template <typename T>
using Vec2 = glm::vec<2, T>;
template <typename T>
using Vec3 = glm::vec<3, T>;

// --- Input policy -------------------------------------------------------------------------

template <typename T>
T sanitizeVelocityComponent(T v) {
  return std::isnan(v) ? T(0) : std::clamp(v, -T(shader::kMbFloatMax), T(shader::kMbFloatMax));
}

template <typename T>
Vec2<T> sanitizeVelocity(Vec2<T> v) {
  return {sanitizeVelocityComponent(v.x), sanitizeVelocityComponent(v.y)};
}

template <typename T>
T sanitizeDepth(T z) {
  return (std::isnan(z) || z > T(shader::kMbFarDepth)) ? T(shader::kMbFarDepth) : std::max(z, T(0));
}

template <typename T>
T sanitizeColorChannel(T c) {
  return std::isfinite(c) ? c : T(0);
}

template <typename T>
Vec3<T> sanitizeColor(Vec3<T> c) {
  return {sanitizeColorChannel(c.x), sanitizeColorChannel(c.y), sanitizeColorChannel(c.z)};
}

// --- Velocity clamp and 0..1 encode -------------------------------------------------------

template <typename T>
Vec2<T> clampToRadius(Vec2<T> v, T radius) {
  const T length2 = v.x * v.x + v.y * v.y;
  const T radius2 = radius * radius;
  if (length2 <= radius2) return v;
  const Vec2<T> unit = v / std::max(std::abs(v.x), std::abs(v.y));
  const T unitLength = std::sqrt(unit.x * unit.x + unit.y * unit.y);
  return unit * (radius / unitLength);
}

template <typename T>
Vec2<T> encodeVelocity(Vec2<T> v, T radius) {
  return glm::clamp((v / radius) * T(0.5) + T(0.5), T(0), T(1));
}

template <typename T>
Vec2<T> quantizeEncoded(Vec2<T> e, VelocityEncoding encoding) {
  if (encoding == VelocityEncoding::Unorm16) return glm::floor(e * T(65535) + T(0.5)) / T(65535);
  if (encoding == VelocityEncoding::Unorm8) return glm::floor(e * T(255) + T(0.5)) / T(255);
  return e;
}

template <typename T>
Vec2<T> decodeVelocity(Vec2<T> e, T radius) {
  return (e * T(2) - T(1)) * radius;
}

template <typename T>
T speedSquared(Vec2<T> v) {
  return v.x * v.x + v.y * v.y;
}

// --- Reconstruction weights ---------------------------------------------------------------

template <typename T>
T cone(T d, T speed) {
  return std::clamp(T(1) - d / speed, T(0), T(1));
}

// GLSL's smoothstep, spelled out: t = clamp((x - e0) / (e1 - e0), 0, 1); t * t * (3 - 2 t).
template <typename T>
T smoothstep(T edge0, T edge1, T x) {
  const T t = std::clamp((x - edge0) / (edge1 - edge0), T(0), T(1));
  return t * t * (T(3) - T(2) * t);
}

template <typename T>
T cylinder(T d, T speed) {
  return T(1) - smoothstep(T(0.95) * speed, T(1.05) * speed, d);
}

template <typename T>
T softDepthCompare(T za, T zb, T extent) {
  return std::clamp(T(1) - (za - zb) / extent, T(0), T(1));
}

template <typename T>
T jitter(glm::ivec2 p, JitterPattern pattern) {
  if (pattern == JitterPattern::Checkerboard) return ((p.x + p.y) & 1) == 0 ? T(-0.25) : T(0.25);
  if (pattern == JitterPattern::Random4x4) {
    constexpr int strata[16] = {FXT_MB_RANDOM_4X4_STRATA};
    return (T(strata[4 * (p.y & 3) + (p.x & 3)]) + T(0.5)) / T(16) - T(0.5);
  }
  return T(0);
}

template <typename T>
T tapPosition(int i, T j, int taps) {
  return T(-1) + T(2) * (T(i) + j + T(1)) / T(taps + 1);
}

// GLSL converts float to int by truncation toward zero, as static_cast does; floor() makes the
// value integral first, so the two agree for every finite position.
template <typename T>
glm::ivec2 tapTexel(glm::ivec2 x, Vec2<T> v, T t, int width, int height) {
  const Vec2<T> p = glm::floor(Vec2<T>(x) + v * t + T(0.5));
  return glm::clamp(glm::ivec2(p), glm::ivec2(0), glm::ivec2(width - 1, height - 1));
}

}  // namespace fxt::mbmath
