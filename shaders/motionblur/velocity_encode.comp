// Pass 1 of 4: clamp each pixel's velocity to the max radius, encode it to 0..1 (quantized as
// the setting says) and pack it with the depth: velocity in xy, depth in z (the seed's "packed
// depth", which saves the reconstruction a fetch per tap).
#version 460
#extension GL_GOOGLE_include_directive : require

#include "motion_blur_common.glsl"

layout(local_size_x = FXT_MB_GROUP_SIZE, local_size_y = FXT_MB_GROUP_SIZE) in;

layout(set = 0, binding = 0, rg32f) uniform readonly image2D uVelocity;  // px, half exposure
layout(set = 0, binding = 1, r32f) uniform readonly image2D uDepth;      // linear, +inf on sky
layout(set = 0, binding = 2, rgba32f) uniform writeonly image2D uPacked;

void main() {
  const ivec2 x = ivec2(gl_GlobalInvocationID.xy);
  if (x.x >= pc.c.width || x.y >= pc.c.height) return;

  const vec2 v = clampToRadius(sanitizeVelocity(imageLoad(uVelocity, x).xy), pc.c.maxRadius);
  const vec2 encoded = quantizeEncoded(encodeVelocity(v, pc.c.maxRadius));
  const float z = sanitizeDepth(imageLoad(uDepth, x).x);
  // The seed split depth over z and w of an 8-bit target; in float32 z holds it exactly, and w
  // stays 0.
  imageStore(uPacked, x, vec4(encoded, z, 0.0));
}
