// Pass 4: the obscurance gather. Around each pixel's camera-space point C (reconstructed from its
// depth and the camera) with normal n, `kTaps` depth reads on a spiral of screen radius
// r * projScale / z_C (clamped to maxDiskRadius), rotated per pixel, each optionally mirrored
// through the center (current gen); a tap ssR px out reads the depth pyramid at level
// findMSB(ssR) - q (DX11, SAO). Each tap's point Q adds falloff(Q - C, n, z_C), and
// V = clamp(1 - aoScale * sum, 0, 1). Output: (V, z_C), the depth packed beside the AO for the
// blur, as the seed does; sky: (1, kAoSkyDepth).
#version 460
#extension GL_GOOGLE_include_directive : require

#include "ao_common.glsl"

layout(local_size_x = FXT_AO_GROUP_SIZE, local_size_y = FXT_AO_GROUP_SIZE) in;

layout(set = 0, binding = 0, r32f) uniform readonly image2D uAtlas;
layout(set = 0, binding = 1, rgba32f) uniform readonly image2D uNormals;  // xyz unit
layout(set = 0, binding = 2, std430) readonly buffer Tables {
  AoTables t;
} uTables;
layout(set = 0, binding = 3, rg32f) uniform writeonly image2D uPacked;  // (V, z)

// The obscurance of the tap that reads full-resolution texel q (clamped to the image, as a
// clamp-to-edge sampler would) at pyramid level m.
float tapObscurance(ivec2 q, int m, vec3 center, vec3 n, float zC) {
  const ivec2 texel = clamp(q, ivec2(0), ivec2(pc.c.width - 1, pc.c.height - 1));
  const ivec2 mipTexel = min(texel >> m, ivec2(uTables.t.mipWidth[m] - 1, uTables.t.mipHeight[m] - 1));
  const float z = imageLoad(uAtlas, ivec2(uTables.t.mipOriginX[m], uTables.t.mipOriginY[m]) + mipTexel).x;
  if (isSky(z)) return 0.0;  // the sky occludes nothing
  precise vec3 v = reconstructPosition(texel, z) - center;
  return falloff(v, n, zC);
}

void main() {
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (p.x >= pc.c.width || p.y >= pc.c.height) return;
  const float zC = imageLoad(uAtlas, p).x;
  if (isSky(zC)) {
    imageStore(uPacked, p, vec4(1.0, zC, 0.0, 0.0));
    return;
  }
  const vec3 center = reconstructPosition(p, zC);
  const vec3 n = imageLoad(uNormals, p).xyz;
  precise float diskRadius = min((pc.c.projScale * pc.c.radius) / zC, pc.c.maxDiskRadius);

  const int cell = FXT_AO_ROTATION_TILE * (p.y & (FXT_AO_ROTATION_TILE - 1)) + (p.x & (FXT_AO_ROTATION_TILE - 1));
  const float rc = kRotate ? uTables.t.rotationCos[cell] : 1.0;
  const float rs = kRotate ? uTables.t.rotationSin[cell] : 0.0;

  const int positions = kMirrored ? kTaps / 2 : kTaps;
  precise float sum = 0.0;
  for (int i = 0; i < positions; ++i) {
    precise float dx = uTables.t.tapX[i] * rc - uTables.t.tapY[i] * rs;
    precise float dy = uTables.t.tapX[i] * rs + uTables.t.tapY[i] * rc;
    precise float ssR = uTables.t.tapAlpha[i] * diskRadius;
    precise vec2 offset = floor(vec2(dx, dy) * ssR + 0.5);  // the nearest texel
    const ivec2 d = ivec2(offset);
    const int m = mipLevelFor(ssR);
    sum += tapObscurance(p + d, m, center, n, zC);
    if (kMirrored) sum += tapObscurance(p - d, m, center, n, zC);
  }
  precise float visibility = clamp(1.0 - pc.c.aoScale * sum, 0.0, 1.0);
  imageStore(uPacked, p, vec4(visibility, zC, 0.0, 0.0));
}
