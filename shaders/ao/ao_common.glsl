// The per-pixel math of the AO passes, shared by their shaders. Every function has a C++ twin of
// the same name in effects/ao/ao_math.h: edit the two together.
//
// All arithmetic is `precise`: without it the driver may fuse a * b + c into one FMA, and the
// result (a tap's texel, a falloff past its threshold) could differ from the twin by a rounding.
// Only correctly rounded operations are used (+ - * / sqrt floor), so the twin can match bits.
#ifndef FXT_SHADERS_AO_COMMON_GLSL
#define FXT_SHADERS_AO_COMMON_GLSL

#include "ao_shared.h"

layout(push_constant) uniform PushConstants {
  AoConstants c;
} pc;

layout(constant_id = FXT_AO_SPEC_TAPS) const int kTaps = FXT_AO_DEFAULT_TAPS;
layout(constant_id = FXT_AO_SPEC_MIRRORED) const bool kMirrored = FXT_AO_DEFAULT_MIRRORED;
layout(constant_id = FXT_AO_SPEC_FALLOFF) const int kFalloff = FXT_AO_DEFAULT_FALLOFF;
layout(constant_id = FXT_AO_SPEC_DEPTH_MAPPING) const int kDepthMapping = FXT_AO_DEFAULT_DEPTH_MAPPING;
layout(constant_id = FXT_AO_SPEC_NORMAL_ENCODING) const int kNormalEncoding = FXT_AO_DEFAULT_NORMAL_ENCODING;
layout(constant_id = FXT_AO_SPEC_BLUR_RADIUS) const int kBlurRadius = FXT_AO_DEFAULT_BLUR_RADIUS;
layout(constant_id = FXT_AO_SPEC_ROTATE) const bool kRotate = FXT_AO_DEFAULT_ROTATE;

// --- Depth: what the depth image holds -> camera-space z (positive, linear) --------------------

bool isSky(float z) {
  return z >= kAoSkyDepth;
}

// A linear depth as the G-buffer gives it: +inf, NaN and anything at or past kAoMaxDepth is sky;
// negative, zero and tiny depths are clamped to kAoMinDepth (a surface at the camera).
float sanitizeLinearDepth(float z) {
  if (isnan(z) || z >= kAoMaxDepth) return kAoSkyDepth;
  return max(z, kAoMinDepth);
}

// Device depth d in [0, 1] back to linear depth, with the camera's near and far planes:
// standard z = near / (1 - d k), reversed z = near / (d k + near / far), k = 1 - near / far.
// The clear value (1 standard, 0 reversed), anything past it and NaN are sky. In standard z the
// denominator cancels towards near / far as d -> 1: that is the float error the suite measures.
float linearizeDeviceDepth(float d) {
  if (kDepthMapping == FXT_AO_DEPTH_STANDARD) {
    if (!(d < 1.0)) return kAoSkyDepth;
    precise float denominator = 1.0 - max(d, 0.0) * pc.c.depthK;
    precise float z = pc.c.depthNear / denominator;
    return z;
  }
  if (!(d > 0.0)) return kAoSkyDepth;
  precise float denominator = min(d, 1.0) * pc.c.depthK + pc.c.depthNearOverFar;
  precise float z = pc.c.depthNear / denominator;
  return z;
}

float cameraSpaceZ(float stored) {
  if (kDepthMapping == FXT_AO_DEPTH_LINEAR) return sanitizeLinearDepth(stored);
  return sanitizeLinearDepth(linearizeDeviceDepth(stored));
}

// --- Camera-space positions (the G-buffer's pinhole: x right, y up, looking down -z) -----------

// The camera-space point that pixel p (row 0 at the top) sees at linear depth z: its center
// (p + 1/2) through the principal point, scaled by z / projScale.
vec3 reconstructPosition(ivec2 p, float z) {
  precise float sx = (float(p.x) + 0.5) - pc.c.halfWidth;
  precise float sy = pc.c.halfHeight - (float(p.y) + 0.5);
  precise float x = (sx * pc.c.invProjScale) * z;
  precise float y = (sy * pc.c.invProjScale) * z;
  return vec3(x, y, -z);
}

// --- Normals -------------------------------------------------------------------------------------

// n / |n|, or the camera-facing (0, 0, 1) for a zero, tiny, huge or non-finite n.
vec3 safeNormalize(vec3 n) {
  precise float n2 = n.x * n.x + n.y * n.y + n.z * n.z;
  if (!(n2 > kAoMinNormal2 && n2 < kAoMaxNormal2)) return vec3(0.0, 0.0, 1.0);
  precise float length = sqrt(n2);
  precise vec3 unit = n / length;
  return unit;
}

// The octahedral map (Meyer et al. 2010, "On floating-point normal vectors") back to a direction:
// e in [0, 1]^2 -> f in [-1, 1]^2 -> the octahedron |x| + |y| + |z| = 1, lower half unfolded.
vec3 octahedralDecode(vec2 e) {
  precise float fx = e.x * 2.0 - 1.0;
  precise float fy = e.y * 2.0 - 1.0;
  precise float nz = (1.0 - abs(fx)) - abs(fy);
  precise float t = max(-nz, 0.0);
  precise float nx = fx >= 0.0 ? fx - t : fx + t;
  precise float ny = fy >= 0.0 ? fy - t : fy + t;
  return safeNormalize(vec3(nx, ny, nz));
}

// --- The gather -----------------------------------------------------------------------------------

// SAO's pyramid level for a tap ssR px from the center: floor(log2 ssR) - q, by integer bit
// position so that ssR < 1 (and ssR = 0: no log2(0)) is simply level 0.
int mipLevelFor(float ssR) {
  return clamp(findMSB(int(ssR)) - pc.c.mipOffsetLog2, 0, pc.c.mipLevels - 1);
}

// The obscurance one tap at v = Q - C adds, for the center's unit normal n and depth zC. Zero
// outside the radius and for the center itself (v = 0, which has no direction).
float falloff(vec3 v, vec3 n, float zC) {
  precise float vv = v.x * v.x + v.y * v.y + v.z * v.z;
  precise float r2 = pc.c.radius * pc.c.radius;
  if (!(vv < r2) || vv == 0.0) return 0.0;
  precise float vn = v.x * n.x + v.y * n.y + v.z * n.z;
  if (kFalloff == FXT_AO_FALLOFF_ALCHEMY) {
    // max(u.n - bias zC / r, 0) / (u.u + eps) in units of r (u = v / r).
    precise float f = max(vn - pc.c.bias * zC, 0.0) * pc.c.radius / (vv + kAoFalloffEpsilon * r2);
    return f;
  }
  if (kFalloff == FXT_AO_FALLOFF_SAO) {
    // (1 - u.u)^3 max(u.n - bias, 0) / (u.u + eps) in units of r.
    precise float g = 1.0 - vv / r2;
    precise float f =
        ((g * g) * g) * (max(vn - pc.c.bias * pc.c.radius, 0.0) * pc.c.radius / (vv + kAoFalloffEpsilon * r2));
    return f;
  }
  // The seed: max(1 - |v|/r, 0) * max(v.n / |v| - bias, 0); |v| < r here, so the first is > 0.
  precise float len = sqrt(vv);
  precise float f = (1.0 - len / pc.c.radius) * max(vn / len - pc.c.bias, 0.0);
  return f;
}

// --- The bilateral blur ---------------------------------------------------------------------------

// 1 for a tap at the center's depth, falling linearly to 0 at a relative depth difference of
// 1 / blurSensitivity: taps across a depth edge do not bleed into it.
float depthWeight(float zTap, float zCenter) {
  precise float relative = abs(zTap - zCenter) / zCenter;
  precise float w = max(1.0 - pc.c.blurSensitivity * relative, 0.0);
  return w;
}

#endif  // FXT_SHADERS_AO_COMMON_GLSL
