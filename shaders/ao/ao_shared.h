// The AO passes' push constants, tables, specialization-constant ids, enum values and constants,
// shared by shaders/ao/*.comp and effects/ao/ so that the two cannot drift.
#ifndef FXT_SHADERS_AO_SHARED_H
#define FXT_SHADERS_AO_SHARED_H

#include "../common/host_shared.h"

// Every pass runs 8 x 8 invocations per workgroup, one per texel it writes.
#define FXT_AO_GROUP_SIZE 8

// Table sizes (AoTables below): the largest tap count, pyramid depth and blur radius.
#define FXT_AO_MAX_TAPS 64
#define FXT_AO_MAX_MIP_LEVELS 16
#define FXT_AO_MAX_BLUR_RADIUS 16
// The per-pixel rotation repeats over a 4 x 4 pixel tile (the seed's "random vector" texture).
#define FXT_AO_ROTATION_TILE 4
#define FXT_AO_ROTATIONS 16

// Specialization constant ids: the knobs that change the shape of a shader (loop counts and
// branches), so that the driver compiles each setting as its own straight-line code.
#define FXT_AO_SPEC_TAPS 0            // int, depth reads per pixel, [1, FXT_AO_MAX_TAPS]
#define FXT_AO_SPEC_MIRRORED 1        // bool, each spiral position also reads its mirror image
#define FXT_AO_SPEC_FALLOFF 2         // int, one of FXT_AO_FALLOFF_*
#define FXT_AO_SPEC_DEPTH_MAPPING 3   // int, one of FXT_AO_DEPTH_*
#define FXT_AO_SPEC_NORMAL_ENCODING 4 // int, one of FXT_AO_NORMALS_*
#define FXT_AO_SPEC_BLUR_RADIUS 5     // int, px, [1, FXT_AO_MAX_BLUR_RADIUS]
#define FXT_AO_SPEC_ROTATE 6          // bool, rotate the spiral per pixel

// Defaults of those knobs, defined once: AoEffectSettings (effects/ao/ao_settings.h) initializes
// its fields from them and the shaders' specialization constants default to them.
#define FXT_AO_DEFAULT_TAPS 9
#define FXT_AO_DEFAULT_MIRRORED false
#define FXT_AO_DEFAULT_FALLOFF FXT_AO_FALLOFF_SEED
#define FXT_AO_DEFAULT_DEPTH_MAPPING FXT_AO_DEPTH_LINEAR
#define FXT_AO_DEFAULT_NORMAL_ENCODING FXT_AO_NORMALS_FLOAT
#define FXT_AO_DEFAULT_BLUR_RADIUS 4
#define FXT_AO_DEFAULT_ROTATE true

// AoFalloff (effects/ao/ao_settings.h): the per-tap obscurance function.
#define FXT_AO_FALLOFF_SEED 0     // the seed's max(1 - |v|/r, 0) * max(v.n/|v| - bias, 0)
#define FXT_AO_FALLOFF_ALCHEMY 1  // McGuire et al. 2011: max(v.n - bias z_C, 0) / (v.v + eps)
#define FXT_AO_FALLOFF_SAO 2      // McGuire et al. 2012: (r^2 - v.v)^3 max(v.n - bias, 0) / (v.v + eps)

// What the depth image the camera-space-z pass reads holds.
#define FXT_AO_DEPTH_LINEAR 0    // linear depth -z_camera (the G-buffer's float, emulation off)
#define FXT_AO_DEPTH_STANDARD 1  // device depth in [0, 1]: 0 at the near plane, 1 at the far one
#define FXT_AO_DEPTH_REVERSED 2  // device depth in [0, 1]: 1 at the near plane, 0 at the far one

// What the G-buffer normal image the normal-decode pass reads holds (camera space).
#define FXT_AO_NORMALS_FLOAT 0  // xyz: the normal in 32-bit float
#define FXT_AO_NORMALS_OCT8 1   // xy: octahedral encoding, each channel k / 255

FXT_SHADER_NAMESPACE_BEGIN

// Camera-space z of sky pixels (and NaN depth, and device depth at the clear value): one value
// that no surface has, so every pass can tell sky apart without an extra channel. Sky never
// enters arithmetic: taps on it occlude nothing, blur taps on it weigh nothing.
FXT_SHADER_CONSTANT float kAoSkyDepth = 1.0e30f;
// Surfaces: camera-space z is clamped to [kAoMinDepth, kAoMaxDepth). The lower end keeps the
// projected radius r * projScale / z finite at depth 0; depths at or over the upper end read as
// sky (reconstructed positions then stay below ~1e24, whose squares still fit a float).
FXT_SHADER_CONSTANT float kAoMinDepth = 1.0e-6f;
FXT_SHADER_CONSTANT float kAoMaxDepth = 1.0e18f;
// A normal whose squared length is outside (kAoMinNormal2, kAoMaxNormal2), or not a number,
// cannot be normalized reliably: it is replaced by the normal facing the camera, (0, 0, 1).
FXT_SHADER_CONSTANT float kAoMinNormal2 = 1.0e-12f;
FXT_SHADER_CONSTANT float kAoMaxNormal2 = 1.0e12f;
// The screen radius (px) is clamped to this even without a pixel clamp: far past any image side,
// so it changes no tap, but int(ssR) stays exact and defined.
FXT_SHADER_CONSTANT float kAoMaxDiskRadius = 131072.0f;
// Alchemy's and SAO's epsilon, relative to r^2 (SAO's 0.01 for r = 1 m): large on purpose, it
// keeps taps in cracks from over-darkening (McGuire et al. 2012, reference code).
FXT_SHADER_CONSTANT float kAoFalloffEpsilon = 0.01f;

// Push constants of every AO pass (std430; scalars only, so there is no padding).
struct AoConstants {
  int width;              // px, full-resolution image width, [1, 16384]
  int height;             // px, full-resolution image height, [1, 16384]
  int mipLevels;          // levels of the depth pyramid including full resolution, [1, 16]
  int mipLevel;           // DepthMipPass: the level this dispatch writes, [1, mipLevels); else 0
  int mipOffsetLog2;      // log2 px, [0, 10]: a tap ssR px away reads level findMSB(ssR) - this
  int blurAxis;           // BilateralBlurPass: 0 horizontal, 1 vertical; else 0
  float halfWidth;        // px, width / 2: the principal point
  float halfHeight;       // px, height / 2
  float invProjScale;     // 1 / projScale
  float projScale;        // px: (height / 2) / tan(fovY / 2), the pixel size of a unit-long
                          //   object at unit depth; converts the world radius to pixels
  float radius;           // world units, [1e-6, 1e6]: the AO radius r
  float maxDiskRadius;    // px, [1, kAoMaxDiskRadius]: the pixel clamp, or kAoMaxDiskRadius
  float bias;             // unitless, [0, 1): the falloff's bias (docs/effects-ao.md)
  float aoScale;          // intensity * falloff normalization / taps: V = 1 - aoScale * sum
  float depthNear;        // world units: the near plane, for device-depth linearization
  float depthK;           // 1 - near / far
  float depthNearOverFar; // near / far
  float blurSensitivity;  // unitless, [0, 1e6]: a blur tap's weight falls to 0 at a depth
                          //   difference of 1 / blurSensitivity of the center's depth
};

// Per-setting tables (a read-only storage buffer, std430, scalars only): computed once on the
// host in double and rounded to float, so the shader and the C++ twin use the same numbers.
struct AoTables {
  float tapX[FXT_AO_MAX_TAPS];       // unit direction of spiral position i, before the rotation
  float tapY[FXT_AO_MAX_TAPS];
  float tapAlpha[FXT_AO_MAX_TAPS];   // its distance as a fraction of the screen radius, (0, 1)
  float rotationCos[FXT_AO_ROTATIONS];  // rotation of tile cell k: (cos, sin) of its angle
  float rotationSin[FXT_AO_ROTATIONS];
  float blurWeight[FXT_AO_MAX_BLUR_RADIUS + 1];  // spatial weight of a blur tap r px away
  int mipOriginX[FXT_AO_MAX_MIP_LEVELS];  // where level m sits in the depth mip atlas
  int mipOriginY[FXT_AO_MAX_MIP_LEVELS];
  int mipWidth[FXT_AO_MAX_MIP_LEVELS];    // its size, max(1, width >> m) x max(1, height >> m)
  int mipHeight[FXT_AO_MAX_MIP_LEVELS];
};

FXT_SHADER_NAMESPACE_END

#endif  // FXT_SHADERS_AO_SHARED_H
