#include "effects/ao/ao_params.h"

#include <algorithm>

#include "core/error.h"

namespace fxt {

namespace {

constexpr int kMaxSide = 16384;

float f32(double v) { return static_cast<float>(v); }

void fillTables(AoEffectParams& p) {
  auto& t = p.tables;
  const auto& k = p.kernel;
  for (std::size_t i = 0; i < k.tapAlpha.size(); ++i) {
    t.tapX[i] = f32(k.tapDirections[i].x);
    t.tapY[i] = f32(k.tapDirections[i].y);
    t.tapAlpha[i] = f32(k.tapAlpha[i]);
  }
  for (std::size_t i = 0; i < k.rotations.size(); ++i) {
    t.rotationCos[i] = f32(k.rotations[i].x);
    t.rotationSin[i] = f32(k.rotations[i].y);
  }
  for (std::size_t r = 0; r < k.blurWeights.size(); ++r) t.blurWeight[r] = f32(k.blurWeights[r]);
  for (std::size_t m = 0; m < p.atlas.levels.size(); ++m) {
    t.mipOriginX[m] = p.atlas.levels[m].x;
    t.mipOriginY[m] = p.atlas.levels[m].y;
    t.mipWidth[m] = p.atlas.levels[m].width;
    t.mipHeight[m] = p.atlas.levels[m].height;
  }
}

}  // namespace

DepthMapping depthMappingOf(const AoEffectSettings& s) {
  if (s.depthFormat == DepthFormat::Linear) return DepthMapping::Linear;
  return s.reversedZ ? DepthMapping::Reversed : DepthMapping::Standard;
}

AoVariant variantOf(const AoEffectSettings& s) {
  return {s.taps,           s.mirroredTaps,     s.falloff,    depthMappingOf(s),
          s.normalSource,   s.normalEncoding,   s.blurRadius, s.randomRotation};
}

double falloffNormalization(AoFalloff falloff) {
  switch (falloff) {
    case AoFalloff::Seed: return 1.0;
    case AoFalloff::Alchemy: return 2.0;
    case AoFalloff::Sao: return 5.0;
  }
  return 1.0;
}

AoEffectParams resolveAoEffect(const AoEffectSettings& s, const AoCamera& camera, int width,
                               int height) {
  validate(s);
  validate(camera);
  if (width < 1 || height < 1 || width > kMaxSide || height > kMaxSide) {
    throw makeError("ao: image size {}x{} out of range (1..{} per side)", width, height, kMaxSide);
  }
  AoEffectParams p;
  p.variant = variantOf(s);
  p.camera = camera;
  p.kernel = aoKernel(s);
  const int levels = std::min(s.mipLevels, maxDepthMipLevels(width, height));
  p.atlas = depthMipAtlas(width, height, levels);

  auto& e = p.exact;
  e.halfWidth = 0.5 * width;
  e.halfHeight = 0.5 * height;
  e.projScale = camera.projScale(height);
  e.invProjScale = 1.0 / e.projScale;
  e.radius = s.radius;
  e.maxDiskRadius = s.pixelClamp ? std::min(*s.pixelClamp, double(shader::kAoMaxDiskRadius))
                                 : double(shader::kAoMaxDiskRadius);
  e.bias = aoBias(s);
  e.aoScale = s.intensity * falloffNormalization(s.falloff) / s.taps;
  e.depthNear = camera.nearPlane;
  e.depthNearOverFar = camera.nearPlane / camera.farPlane;
  e.depthK = 1.0 - e.depthNearOverFar;
  e.blurSensitivity = s.blurDepthSensitivity;

  auto& c = p.constants;
  c.width = width;
  c.height = height;
  c.mipLevels = levels;
  c.mipLevel = 0;
  c.mipOffsetLog2 = s.mipOffsetLog2;
  c.blurAxis = 0;
  c.halfWidth = f32(e.halfWidth);
  c.halfHeight = f32(e.halfHeight);
  c.invProjScale = f32(e.invProjScale);
  c.projScale = f32(e.projScale);
  c.radius = f32(e.radius);
  c.maxDiskRadius = f32(e.maxDiskRadius);
  c.bias = f32(e.bias);
  c.aoScale = f32(e.aoScale);
  c.depthNear = f32(e.depthNear);
  c.depthK = f32(e.depthK);
  c.depthNearOverFar = f32(e.depthNearOverFar);
  c.blurSensitivity = f32(e.blurSensitivity);
  fillTables(p);
  return p;
}

}  // namespace fxt
