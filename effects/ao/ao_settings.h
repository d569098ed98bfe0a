// Every knob of the screen-space AO shader port as one plain struct, and the seed's two tiers
// (current gen, DX11) as named instances of it. Settings say what to do; AoEffectParams
// (ao_params.h) is what they become for one camera and image size. Each knob's one name, unit
// and range are in its knob table (ao_knob_table.h); the defaults of the specialization-constant
// knobs come from shaders/ao/ao_shared.h, which the shaders read too.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "shaders/ao/ao_shared.h"

namespace fxt {

// The per-tap obscurance function ("modular functions": the seed invites trying others).
enum class AoFalloff {
  Seed,     // the seed's max(1 - |v|/r, 0) * max(v.n/|v| - bias, 0); bias is a cosine
  Alchemy,  // McGuire et al. 2011: max(v.n - bias z_C, 0) / (v.v + eps); bias per unit depth
  Sao,      // McGuire et al. 2012: (1 - v.v/r^2)^3 max(v.n - bias r, 0) / (v.v + eps); bias in r
};

enum class NormalSource {
  GBuffer,  // the G-buffer's normals (as stored: see NormalEncoding)
  Depth,    // derived from the depth buffer, for renderers without stored normals
};

// Production-format emulation of the depth input (DESIGN.md, "G-buffer").
enum class DepthFormat {
  Linear,  // the G-buffer's 32-bit float linear depth: no emulation (the default)
  D24,     // 24-bit UNORM device depth with the camera's near and far planes
  D32F,    // 32-bit float device depth with the camera's near and far planes
};

// Production-format emulation of the normal input.
enum class NormalEncoding {
  Float,  // 32-bit float camera-space normals: no emulation (the default)
  Oct8,   // 8-bit-per-channel octahedral camera-space normals
};

struct AoEffectSettings {
  std::string name = "custom";  // the tier this came from, or "custom"

  // --- The gather ---
  int taps = FXT_AO_DEFAULT_TAPS;               // depth reads per pixel, [1, 64]; even when mirrored
  bool mirroredTaps = FXT_AO_DEFAULT_MIRRORED;  // each spiral position also reads its mirror image through the
                              //   center: taps / 2 positions (current gen)
  double radius = 0.5;        // world units, [1e-6, 1e6]: the AO radius r
  std::optional<double> pixelClamp;  // px, [1, 131072]: the longest screen radius of the tap
                                     //   disk; unset: no clamp (DX11)
  std::optional<double> bias;        // unitless, [0, 1): the falloff's bias (see AoFalloff);
                                     //   unset: the falloff's default, aoDefaultBias()
  double intensity = 1.0;            // unitless, [0, 1000]: V = 1 - intensity * (normalized sum)
  std::optional<double> spiralTurns; // turns, (0, 1000]: how often the spiral winds around its
                                     //   center; unset: chosen for the tap count, aoSpiralTurns()
  bool randomRotation = FXT_AO_DEFAULT_ROTATE;        // rotate the spiral per pixel (a 4 x 4 tile of angles)
  int mipLevels = 1;         // depth pyramid levels including full resolution, [1, 16]; capped
                             //   at what the image size allows. 1: full resolution only
  int mipOffsetLog2 = 3;     // log2 px, [0, 10]: SAO's q, a tap ssR px out reads level
                             //   floor(log2 ssR) - q
  AoFalloff falloff = static_cast<AoFalloff>(FXT_AO_DEFAULT_FALLOFF);
  NormalSource normalSource = NormalSource::GBuffer;

  // --- The bilateral blur ---
  int blurRadius = FXT_AO_DEFAULT_BLUR_RADIUS;                 // px, [0, 16]: taps on each side per axis; 0: no blur
  double blurDepthSensitivity = 25.0; // unitless, [0, 1e6]: a tap's weight reaches 0 at a depth
                                      //   difference of 1 / this of the center's depth

  // --- Production-format emulation of the inputs (off by default) ---
  DepthFormat depthFormat = DepthFormat::Linear;
  bool reversedZ = false;  // device depth 1 at near, 0 at far; only with D24 or D32F
  NormalEncoding normalEncoding = static_cast<NormalEncoding>(FXT_AO_DEFAULT_NORMAL_ENCODING);
};

// The seed's current-gen column: 4 taps at full resolution (mip levels 1), spiral, random
// rotation, mirrored taps (2 positions and their mirrors), radius clamped to 20 px.
inline const AoEffectSettings kAoCurrentGen = [] {
  AoEffectSettings s;
  s.name = "current-gen";
  s.taps = 4;
  s.mirroredTaps = true;
  s.pixelClamp = 20.0;
  s.mipLevels = 1;
  return s;
}();

// The seed's DX11 column: 9 samples on a procedural spiral, no radius clamp, depth mips
// (SAO's MAX_MIP_LEVEL 5: levels 0..5).
inline const AoEffectSettings kAoDx11 = [] {
  AoEffectSettings s;
  s.name = "dx11";
  s.taps = 9;
  s.mirroredTaps = false;
  s.pixelClamp.reset();
  s.mipLevels = 6;
  return s;
}();

// "current-gen" or "dx11"; throws fxt::Error listing the tiers for any other name.
[[nodiscard]] const AoEffectSettings& aoTier(std::string_view name);
[[nodiscard]] std::vector<std::string> aoTierNames();

// The bias when the settings leave it unset: seed 0.05 (a tap must rise ~3 degrees over the
// tangent plane), Alchemy 0.001 (per unit depth), SAO 0.01 (of r, the SAO code's 1 cm at 1 m).
[[nodiscard]] double aoDefaultBias(AoFalloff falloff);
[[nodiscard]] double aoBias(const AoEffectSettings& settings);

// Throws fxt::Error naming the field and its value when a knob is out of range (the checks that
// need the image size are in resolveAoEffect).
void validate(const AoEffectSettings& settings);

// "current-gen: taps 4 (mirrored), radius 0.5, clamp 20 px, ...": logs and metadata.
[[nodiscard]] std::string describe(const AoEffectSettings& settings);

[[nodiscard]] const char* falloffName(AoFalloff falloff);
[[nodiscard]] const char* normalSourceName(NormalSource source);
[[nodiscard]] const char* depthFormatName(DepthFormat format);
[[nodiscard]] const char* normalEncodingName(NormalEncoding encoding);
// Inverses of the names above; throw fxt::Error listing the valid names.
[[nodiscard]] AoFalloff parseFalloff(std::string_view name);
[[nodiscard]] NormalSource parseNormalSource(std::string_view name);
[[nodiscard]] DepthFormat parseDepthFormat(std::string_view name);
[[nodiscard]] NormalEncoding parseNormalEncoding(std::string_view name);

}  // namespace fxt
