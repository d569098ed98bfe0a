// The C++ twin of shaders/ao/ao_common.glsl: the same functions, the same names, the same order
// of operations, on float or double. Edit the two together.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <algorithm>
#include <bit>
#include <cmath>

#include "effects/ao/ao_params.h"

namespace fxt::aomath {

template <typename T>
using Vec3 = glm::vec<3, T>;

// AoConstants in T: for float exactly the shader's push constants (both are the double values
// rounded once), for double the unrounded values.
template <typename T>
struct Constants {
  int width = 1;
  int height = 1;
  int mipLevels = 1;
  int mipOffsetLog2 = 3;
  T halfWidth, halfHeight, invProjScale, projScale, radius, maxDiskRadius, bias, aoScale;
  T depthNear, depthK, depthNearOverFar, blurSensitivity;
  DepthMapping depthMapping = DepthMapping::Linear;
  AoFalloff falloff = AoFalloff::Seed;

  explicit Constants(const AoEffectParams& p)
      : width(p.constants.width),
        height(p.constants.height),
        mipLevels(p.constants.mipLevels),
        mipOffsetLog2(p.constants.mipOffsetLog2),
        halfWidth(T(p.exact.halfWidth)),
        halfHeight(T(p.exact.halfHeight)),
        invProjScale(T(p.exact.invProjScale)),
        projScale(T(p.exact.projScale)),
        radius(T(p.exact.radius)),
        maxDiskRadius(T(p.exact.maxDiskRadius)),
        bias(T(p.exact.bias)),
        aoScale(T(p.exact.aoScale)),
        depthNear(T(p.exact.depthNear)),
        depthK(T(p.exact.depthK)),
        depthNearOverFar(T(p.exact.depthNearOverFar)),
        blurSensitivity(T(p.exact.blurSensitivity)),
        depthMapping(p.variant.depthMapping),
        falloff(p.variant.falloff) {}
};

template <typename T>
constexpr T kSkyDepth = T(shader::kAoSkyDepth);

// --- Depth ---------------------------------------------------------------------------------------

template <typename T>
bool isSky(T z) {
  return z >= kSkyDepth<T>;
}

template <typename T>
T sanitizeLinearDepth(T z) {
  if (std::isnan(z) || z >= T(shader::kAoMaxDepth)) return kSkyDepth<T>;
  return std::max(z, T(shader::kAoMinDepth));
}

template <typename T>
T linearizeDeviceDepth(T d, const Constants<T>& c) {
  if (c.depthMapping == DepthMapping::Standard) {
    if (!(d < T(1))) return kSkyDepth<T>;
    const T denominator = T(1) - std::max(d, T(0)) * c.depthK;
    return c.depthNear / denominator;
  }
  if (!(d > T(0))) return kSkyDepth<T>;
  const T denominator = std::min(d, T(1)) * c.depthK + c.depthNearOverFar;
  return c.depthNear / denominator;
}

template <typename T>
T cameraSpaceZ(T stored, const Constants<T>& c) {
  if (c.depthMapping == DepthMapping::Linear) return sanitizeLinearDepth(stored);
  return sanitizeLinearDepth(linearizeDeviceDepth(stored, c));
}

// --- Positions -----------------------------------------------------------------------------------

template <typename T>
Vec3<T> reconstructPosition(glm::ivec2 p, T z, const Constants<T>& c) {
  const T sx = (T(p.x) + T(0.5)) - c.halfWidth;
  const T sy = c.halfHeight - (T(p.y) + T(0.5));
  return {(sx * c.invProjScale) * z, (sy * c.invProjScale) * z, -z};
}

// --- Normals -------------------------------------------------------------------------------------

template <typename T>
Vec3<T> safeNormalize(Vec3<T> n) {
  const T n2 = n.x * n.x + n.y * n.y + n.z * n.z;
  if (!(n2 > T(shader::kAoMinNormal2) && n2 < T(shader::kAoMaxNormal2))) return {T(0), T(0), T(1)};
  const T length = std::sqrt(n2);
  return n / length;
}

template <typename T>
Vec3<T> octahedralDecode(glm::vec<2, T> e) {
  const T fx = e.x * T(2) - T(1);
  const T fy = e.y * T(2) - T(1);
  const T nz = (T(1) - std::abs(fx)) - std::abs(fy);
  const T t = std::max(-nz, T(0));
  const T nx = fx >= T(0) ? fx - t : fx + t;
  const T ny = fy >= T(0) ? fy - t : fy + t;
  return safeNormalize(Vec3<T>(nx, ny, nz));
}

// --- The gather ----------------------------------------------------------------------------------

// GLSL's findMSB of a non-negative int: the index of its highest set bit, -1 for 0.
inline int findMSB(int v) { return static_cast<int>(std::bit_width(static_cast<unsigned>(v))) - 1; }

template <typename T>
int mipLevelFor(T ssR, const Constants<T>& c) {
  return std::clamp(findMSB(static_cast<int>(ssR)) - c.mipOffsetLog2, 0, c.mipLevels - 1);
}

template <typename T>
T falloff(Vec3<T> v, Vec3<T> n, T zC, const Constants<T>& c) {
  const T vv = v.x * v.x + v.y * v.y + v.z * v.z;
  const T r2 = c.radius * c.radius;
  if (!(vv < r2) || vv == T(0)) return T(0);
  const T vn = v.x * n.x + v.y * n.y + v.z * n.z;
  const T eps = T(shader::kAoFalloffEpsilon);
  if (c.falloff == AoFalloff::Alchemy) {
    return std::max(vn - c.bias * zC, T(0)) * c.radius / (vv + eps * r2);
  }
  if (c.falloff == AoFalloff::Sao) {
    const T g = T(1) - vv / r2;
    return ((g * g) * g) * (std::max(vn - c.bias * c.radius, T(0)) * c.radius / (vv + eps * r2));
  }
  const T len = std::sqrt(vv);
  return (T(1) - len / c.radius) * std::max(vn / len - c.bias, T(0));
}

// --- The bilateral blur --------------------------------------------------------------------------

template <typename T>
T depthWeight(T zTap, T zCenter, const Constants<T>& c) {
  const T relative = std::abs(zTap - zCenter) / zCenter;
  return std::max(T(1) - c.blurSensitivity * relative, T(0));
}

}  // namespace fxt::aomath
