// The per-pixel math of the motion-blur passes, shared by the four shaders. Every function has a
// C++ twin of the same name in effects/motionblur/motion_blur_math.h: edit the two together.
//
// `precise` marks the arithmetic whose result decides something discrete (which texel a tap
// reads, which velocity wins a tile, where a quantized value rounds): without it the driver may
// fuse a * b + c into one FMA, and the decision could differ from the C++ twin by one rounding.
#ifndef FXT_SHADERS_MOTIONBLUR_COMMON_GLSL
#define FXT_SHADERS_MOTIONBLUR_COMMON_GLSL

#include "motion_blur_shared.h"

layout(push_constant) uniform PushConstants {
  MotionBlurConstants c;
} pc;

layout(constant_id = FXT_MB_SPEC_TAPS) const int kTaps = FXT_MB_DEFAULT_TAPS;
layout(constant_id = FXT_MB_SPEC_JITTER) const int kJitter = FXT_MB_DEFAULT_JITTER;
layout(constant_id = FXT_MB_SPEC_ENCODING) const int kEncoding = FXT_MB_DEFAULT_ENCODING;
layout(constant_id = FXT_MB_SPEC_BRANCH) const bool kBranchOnVelocity = FXT_MB_DEFAULT_BRANCH;
layout(constant_id = FXT_MB_SPEC_ALTERNATE) const bool kAlternateVelocities = FXT_MB_DEFAULT_ALTERNATE;

// --- Input policy: what non-finite input becomes (docs/effects-motion-blur.md) ----------------

// NaN: no motion is known, so none; +-Inf: far over any radius, so the largest finite value
// (the radius clamp then keeps its direction).
float sanitizeVelocityComponent(float v) {
  return isnan(v) ? 0.0 : clamp(v, -kMbFloatMax, kMbFloatMax);
}

vec2 sanitizeVelocity(vec2 v) {
  return vec2(sanitizeVelocityComponent(v.x), sanitizeVelocityComponent(v.y));
}

// Sky (+inf), NaN and anything past kMbFarDepth: behind everything. Negative: at the camera.
float sanitizeDepth(float z) {
  return (isnan(z) || z > kMbFarDepth) ? kMbFarDepth : max(z, 0.0);
}

// A non-finite color channel reads as 0, so it can neither spread nor hide: it shows as dark.
float sanitizeColorChannel(float c) {
  return (isnan(c) || isinf(c)) ? 0.0 : c;
}

vec3 sanitizeColor(vec3 c) {
  return vec3(sanitizeColorChannel(c.x), sanitizeColorChannel(c.y), sanitizeColorChannel(c.z));
}

// --- Velocity clamp and 0..1 encode (the seed's first step) ---------------------------------

// Shortens v to at most `radius` px, keeping its direction; velocities within it are unchanged.
vec2 clampToRadius(vec2 v, float radius) {
  precise float length2 = v.x * v.x + v.y * v.y;
  precise float radius2 = radius * radius;
  if (length2 <= radius2) return v;
  // Divide by the larger component first, so that |v| up to FLT_MAX cannot overflow.
  precise vec2 unit = v / max(abs(v.x), abs(v.y));
  precise float unitLength = sqrt(unit.x * unit.x + unit.y * unit.y);
  precise vec2 clamped = unit * (radius / unitLength);
  return clamped;
}

// [-radius, radius] px -> [0, 1], the seed's two-channel encoding.
vec2 encodeVelocity(vec2 v, float radius) {
  precise vec2 e = clamp((v / radius) * 0.5 + 0.5, 0.0, 1.0);
  return e;
}

// What storing the encoded value in a 16- or 8-bit UNORM channel keeps: the nearest of the
// 2^bits - 1 levels, rounded half up (the float -> unorm conversion, made exact here).
vec2 quantizeEncoded(vec2 e) {
  if (kEncoding == FXT_MB_ENCODING_UNORM16) {
    precise vec2 q = floor(e * 65535.0 + 0.5) / 65535.0;
    return q;
  }
  if (kEncoding == FXT_MB_ENCODING_UNORM8) {
    precise vec2 q = floor(e * 255.0 + 0.5) / 255.0;
    return q;
  }
  return e;
}

// [0, 1] -> [-radius, radius] px.
vec2 decodeVelocity(vec2 e, float radius) {
  precise vec2 v = (e * 2.0 - 1.0) * radius;
  return v;
}

// The comparison key of TileMax and NeighborMax: |v|^2, computed the same way on every driver.
float speedSquared(vec2 v) {
  precise float s = v.x * v.x + v.y * v.y;
  return s;
}

// --- Reconstruction weights (McGuire et al. 2012, with positive linear depth) ---------------

// Falls from 1 at the center to 0 at distance `speed`: how much of a footprint of radius
// `speed` (px) reaches distance d (px).
float cone(float d, float speed) {
  return clamp(1.0 - d / speed, 0.0, 1.0);
}

// 1 within `speed` of the center, 0 beyond, with a 10% smooth edge.
float cylinder(float d, float speed) {
  return 1.0 - smoothstep(0.95 * speed, 1.05 * speed, d);
}

// 1 when za is in front of zb (smaller depth), ramping to 0 as za falls softDepthExtent behind.
float softDepthCompare(float za, float zb) {
  return clamp(1.0 - (za - zb) / pc.c.softDepthExtent, 0.0, 1.0);
}

// The per-pixel offset in (-1/2, 1/2) of the whole filter, in tap spacings.
float jitter(ivec2 p) {
  if (kJitter == FXT_MB_JITTER_CHECKERBOARD) {
    return ((p.x + p.y) & 1) == 0 ? -0.25 : 0.25;
  }
  if (kJitter == FXT_MB_JITTER_RANDOM_4X4) {
    const int strata[16] = int[16](FXT_MB_RANDOM_4X4_STRATA);
    return (float(strata[4 * (p.y & 3) + (p.x & 3)]) + 0.5) / 16.0 - 0.5;
  }
  return 0.0;
}

// Where tap i of kTaps sits along its velocity, in [-1, 1]: evenly spaced, the middle one
// (i == (kTaps - 1) / 2) being the center, all shifted together by the jitter j.
float tapPosition(int i, float j) {
  precise float t = -1.0 + 2.0 * (float(i) + j + 1.0) / float(kTaps + 1);
  return t;
}

// The texel that tap t along v reads from pixel x: the nearest one, clamped to the image.
ivec2 tapTexel(ivec2 x, vec2 v, float t) {
  precise vec2 p = floor(vec2(x) + v * t + 0.5);
  return clamp(ivec2(p), ivec2(0), ivec2(pc.c.width - 1, pc.c.height - 1));
}

#endif  // FXT_SHADERS_MOTIONBLUR_COMMON_GLSL
