// Passes 5 and 6: the depth-aware separable bilateral blur, along x then along y (pc.c.blurAxis).
// Each tap within kBlurRadius px weighs its Gaussian spatial weight times depthWeight(): taps
// across a depth edge weigh 0, so the AO does not bleed over silhouettes. Taps outside the image
// or on sky are skipped; the center always counts, so the weights never sum to 0. Reads and
// writes (V, z); z passes through for the next pass. Sky stays (1, kAoSkyDepth).
#version 460
#extension GL_GOOGLE_include_directive : require

#include "ao_common.glsl"

layout(local_size_x = FXT_AO_GROUP_SIZE, local_size_y = FXT_AO_GROUP_SIZE) in;

layout(set = 0, binding = 0, rg32f) uniform readonly image2D uSource;  // (V, z)
layout(set = 0, binding = 1, std430) readonly buffer Tables {
  AoTables t;
} uTables;
layout(set = 0, binding = 2, rg32f) uniform writeonly image2D uBlurred;  // (V, z)

void main() {
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (p.x >= pc.c.width || p.y >= pc.c.height) return;
  const vec2 center = imageLoad(uSource, p).xy;
  if (isSky(center.y)) {
    imageStore(uBlurred, p, vec4(center, 0.0, 0.0));
    return;
  }
  const ivec2 axis = pc.c.blurAxis == 0 ? ivec2(1, 0) : ivec2(0, 1);
  const int extent = pc.c.blurAxis == 0 ? pc.c.width : pc.c.height;
  const int along = pc.c.blurAxis == 0 ? p.x : p.y;
  precise float weightSum = uTables.t.blurWeight[0];
  precise float sum = center.x * weightSum;
  for (int r = -kBlurRadius; r <= kBlurRadius; ++r) {
    if (r == 0 || along + r < 0 || along + r >= extent) continue;
    const vec2 tap = imageLoad(uSource, p + axis * r).xy;
    if (isSky(tap.y)) continue;
    precise float w = uTables.t.blurWeight[abs(r)] * depthWeight(tap.y, center.y);
    sum += tap.x * w;
    weightSum += w;
  }
  precise float blurred = sum / weightSum;
  imageStore(uBlurred, p, vec4(blurred, center.y, 0.0, 0.0));
}
