// Pass 2 (G-buffer normals): the camera-space normal of each pixel, decoded from the stored
// format (32-bit float, or 8-bit octahedral) and normalized; an unusable normal (zero, NaN,
// infinite) becomes the camera-facing (0, 0, 1).
#version 460
#extension GL_GOOGLE_include_directive : require

#include "ao_common.glsl"

layout(local_size_x = FXT_AO_GROUP_SIZE, local_size_y = FXT_AO_GROUP_SIZE) in;

layout(set = 0, binding = 0, rgba32f) uniform readonly image2D uEncoded;  // see FXT_AO_NORMALS_*
layout(set = 0, binding = 1, rgba32f) uniform writeonly image2D uNormals; // xyz unit, w 0

void main() {
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (p.x >= pc.c.width || p.y >= pc.c.height) return;
  const vec4 e = imageLoad(uEncoded, p);
  const vec3 n = kNormalEncoding == FXT_AO_NORMALS_OCT8 ? octahedralDecode(e.xy) : safeNormalize(e.xyz);
  imageStore(uNormals, p, vec4(n, 0.0));
}
