// Pass 1: camera-space z. The depth image (the G-buffer's linear depth, or a D24 / D32F device
// depth with the camera's near and far planes, standard or reversed) becomes positive linear
// camera-space z, sky marked as kAoSkyDepth, written to level 0 of the depth mip atlas.
#version 460
#extension GL_GOOGLE_include_directive : require

#include "ao_common.glsl"

layout(local_size_x = FXT_AO_GROUP_SIZE, local_size_y = FXT_AO_GROUP_SIZE) in;

layout(set = 0, binding = 0, r32f) uniform readonly image2D uDepth;
layout(set = 0, binding = 1, r32f) uniform writeonly image2D uAtlas;  // level 0 at the origin

void main() {
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (p.x >= pc.c.width || p.y >= pc.c.height) return;
  imageStore(uAtlas, p, vec4(cameraSpaceZ(imageLoad(uDepth, p).x), 0.0, 0.0, 0.0));
}
