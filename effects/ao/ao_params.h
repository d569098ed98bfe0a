// The AO settings resolved for one camera and image size: exactly what the shaders receive
// (push constants, the tables buffer, specialization constants), and the same numbers in double
// for the double twin, so that GPU, float twin and double twin are given one setting.
#pragma once

#include "effects/ao/ao_camera.h"
#include "effects/ao/ao_kernel.h"
#include "effects/ao/ao_settings.h"
#include "effects/ao/depth_mip_atlas.h"
#include "shaders/ao/ao_shared.h"

namespace fxt {

// The axis of one bilateral blur pass (AoConstants.blurAxis).
enum class BlurAxis { Horizontal = 0, Vertical = 1 };

// How the depth image reads (the format's mapping, FXT_AO_DEPTH_*).
enum class DepthMapping { Linear, Standard, Reversed };

// The knobs that select a shader variant (specialization constants): fixed per pipeline.
struct AoVariant {
  int taps = 9;
  bool mirrored = false;
  AoFalloff falloff = AoFalloff::Seed;
  DepthMapping depthMapping = DepthMapping::Linear;
  NormalSource normalSource = NormalSource::GBuffer;
  NormalEncoding normalEncoding = NormalEncoding::Float;
  int blurRadius = 4;
  bool rotate = true;

  bool operator==(const AoVariant&) const = default;
};

// AoConstants' floats before rounding (and what the double twin computes with).
struct AoExactConstants {
  double halfWidth = 0.0;
  double halfHeight = 0.0;
  double projScale = 0.0;
  double invProjScale = 0.0;
  double radius = 0.0;
  double maxDiskRadius = 0.0;
  double bias = 0.0;
  double aoScale = 0.0;
  double depthNear = 0.0;
  double depthK = 0.0;
  double depthNearOverFar = 0.0;
  double blurSensitivity = 0.0;
};

struct AoEffectParams {
  shader::AoConstants constants{};  // per image size: the push constants (blurAxis and mipLevel 0)
  shader::AoTables tables{};        // the kernel and the atlas layout, rounded to float
  AoVariant variant;
  AoExactConstants exact;
  AoKernel kernel;
  DepthMipAtlas atlas;
  AoCamera camera;
};

static_assert(sizeof(shader::AoConstants) == 72, "push constants: 18 x 32-bit, no padding");
static_assert(sizeof(shader::AoConstants) <= 128, "Vulkan guarantees 128 bytes of push constants");
static_assert(sizeof(shader::AoTables) ==
                  4 * (3 * FXT_AO_MAX_TAPS + 2 * FXT_AO_ROTATIONS + FXT_AO_MAX_BLUR_RADIUS + 1 +
                       4 * FXT_AO_MAX_MIP_LEVELS),
              "tables: scalars only, std430 float and int arrays have a 4-byte stride");
static_assert(static_cast<int>(AoFalloff::Seed) == FXT_AO_FALLOFF_SEED &&
              static_cast<int>(AoFalloff::Alchemy) == FXT_AO_FALLOFF_ALCHEMY &&
              static_cast<int>(AoFalloff::Sao) == FXT_AO_FALLOFF_SAO);
static_assert(static_cast<int>(DepthMapping::Linear) == FXT_AO_DEPTH_LINEAR &&
              static_cast<int>(DepthMapping::Standard) == FXT_AO_DEPTH_STANDARD &&
              static_cast<int>(DepthMapping::Reversed) == FXT_AO_DEPTH_REVERSED);
static_assert(static_cast<int>(NormalEncoding::Float) == FXT_AO_NORMALS_FLOAT &&
              static_cast<int>(NormalEncoding::Oct8) == FXT_AO_NORMALS_OCT8);

[[nodiscard]] DepthMapping depthMappingOf(const AoEffectSettings& settings);
[[nodiscard]] AoVariant variantOf(const AoEffectSettings& settings);

// The falloff's normalization (V = 1 - intensity * normalization * sum / taps): the seed 1 (the
// mean), Alchemy 2 (its 2 sigma / s), SAO 5 (its reference code's 5 / s).
[[nodiscard]] double falloffNormalization(AoFalloff falloff);

// Validates `settings` and `camera`, and resolves them at width x height (each 1..16384). Mip
// levels are capped at what the size allows. Throws fxt::Error naming the value that is wrong.
[[nodiscard]] AoEffectParams resolveAoEffect(const AoEffectSettings& settings, const AoCamera& camera,
                                             int width, int height);

}  // namespace fxt
