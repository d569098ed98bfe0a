// The motion-blur passes' push constants, specialization-constant ids, enum values and constants,
// shared by shaders/motionblur/*.comp and effects/motionblur/ so that the two cannot drift.
#ifndef FXT_SHADERS_MOTIONBLUR_SHARED_H
#define FXT_SHADERS_MOTIONBLUR_SHARED_H

#include "../common/host_shared.h"

// Every pass runs 8 x 8 invocations per workgroup: one per pixel, or one per tile in TileMax
// and NeighborMax. (16 x 16 measured no faster on lavapipe; bench/README.md.)
#define FXT_MB_GROUP_SIZE 8

// Specialization constant ids: the knobs that change the shape of the shader (loop counts,
// branches), so that the driver compiles each setting as its own straight-line code.
#define FXT_MB_SPEC_TAPS 0       // int, odd, taps including the center
#define FXT_MB_SPEC_JITTER 1     // int, one of FXT_MB_JITTER_*
#define FXT_MB_SPEC_ENCODING 2   // int, one of FXT_MB_ENCODING_*
#define FXT_MB_SPEC_BRANCH 3     // bool, skip the gather where the neighborhood is still
#define FXT_MB_SPEC_ALTERNATE 4  // bool, alternate samples between v_C and v_N

// Defaults of those knobs, defined once: MotionBlurSettings (effects/motionblur/
// motion_blur_settings.h) initializes its fields from them and the shaders' specialization
// constants default to them.
#define FXT_MB_DEFAULT_TAPS 7
#define FXT_MB_DEFAULT_JITTER FXT_MB_JITTER_CHECKERBOARD
#define FXT_MB_DEFAULT_ENCODING FXT_MB_ENCODING_FLOAT
#define FXT_MB_DEFAULT_BRANCH true
#define FXT_MB_DEFAULT_ALTERNATE true

// JitterPattern (effects/motionblur/motion_blur_settings.h).
#define FXT_MB_JITTER_NONE 0
#define FXT_MB_JITTER_CHECKERBOARD 1
#define FXT_MB_JITTER_RANDOM_4X4 2

// VelocityEncoding: the quantization of the 0..1 velocity encode.
#define FXT_MB_ENCODING_FLOAT 0
#define FXT_MB_ENCODING_UNORM16 1
#define FXT_MB_ENCODING_UNORM8 2

// The DX11 tier's 4x4 randomized jitter: pixel (x, y) takes stratum
// kStrata[4 * (y % 4) + x % 4] of the 16 equal strata of (-1/2, 1/2). A fixed random
// permutation of 0..15 (so runs are repeatable) in which each row and each column of the 4x4
// block holds one stratum from each quarter of the range.
#define FXT_MB_RANDOM_4X4_STRATA 1, 11, 12, 4, 14, 7, 0, 10, 9, 3, 5, 15, 6, 13, 8, 2

FXT_SHADER_NAMESPACE_BEGIN

// Speeds (|v|, px) under half a pixel count as half a pixel in the weights: a pixel's own
// footprint has radius 1/2, and McGuire et al. 2012 floor |V| at 0.5 px for the same reason. It
// keeps cone(), cylinder() and the center weight finite at zero velocity.
FXT_SHADER_CONSTANT float kMbMinSpeed = 0.5f;
// The reconstruction's branch: a neighborhood whose largest velocity is at most this long
// (px) cannot blur the pixel visibly, so the pixel keeps its own color (McGuire et al. 2012).
FXT_SHADER_CONSTANT float kMbStillSpeed = 0.5f;
// Sky (+inf), NaN and over-far depths become this: finite, so that depth differences and the
// soft depth compare stay finite down to a softDepthExtent of 1e-9, and behind everything.
FXT_SHADER_CONSTANT float kMbFarDepth = 1.0e20f;
// Weight of the mutually-blurry (cylinder x cylinder) term, from McGuire et al. 2012, Listing 3.
FXT_SHADER_CONSTANT float kMbMutuallyBlurryWeight = 2.0f;
// Largest finite float: +-Inf velocity components become +-this before the radius clamp.
FXT_SHADER_CONSTANT float kMbFloatMax = 3.40282347e38f;

// Push constants of every motion-blur pass (std430; scalars only, so there is no padding).
struct MotionBlurConstants {
  int width;              // px, full-resolution image width, [1, 65536]
  int height;             // px, full-resolution image height, [1, 65536]
  int tileSize;           // px, side of a TileMax tile, [1, 512]
  int tilesX;             // tiles per row, ceil(width / tileSize)
  int tilesY;             // tiles per column, ceil(height / tileSize)
  float maxRadius;        // px, (0, 512]: velocities are clamped to this length, and the 0..1
                          //   encode spans [-maxRadius, maxRadius]
  float softDepthExtent;  // depth units, [1e-9, 1e9]: depth difference over which a sample
                          //   ramps from in front of the center to behind it
  float centerWeight;     // unitless, (0, 1e6]: the center sample weighs
                          //   centerWeight / max(|v_C|, kMbMinSpeed)
};

FXT_SHADER_NAMESPACE_END

#endif  // FXT_SHADERS_MOTIONBLUR_SHARED_H
