// Pass 3: one level of the depth pyramid (McGuire et al. 2012, "Scalable Ambient Obscurance",
// section 2.2): level m keeps one camera-space z of each 2 x 2 block of level m - 1, picked on a
// rotated grid, never an average (an average of two surfaces' depths is a surface neither has).
// All levels live side by side in one r32f atlas (AoTables.mipOrigin*); this dispatch reads
// level m - 1 and writes level m, regions that do not overlap.
#version 460
#extension GL_GOOGLE_include_directive : require

#include "ao_common.glsl"

layout(local_size_x = FXT_AO_GROUP_SIZE, local_size_y = FXT_AO_GROUP_SIZE) in;

layout(set = 0, binding = 0, r32f) uniform image2D uAtlas;
layout(set = 0, binding = 1, std430) readonly buffer Tables {
  AoTables t;
} uTables;

void main() {
  const int m = pc.c.mipLevel;
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (p.x >= uTables.t.mipWidth[m] || p.y >= uTables.t.mipHeight[m]) return;
  // SAO's rotated grid: (2p) + ((p.y & 1) ^ 1, (p.x & 1) ^ 1), clamped into a level whose side
  // may be odd (or 1).
  const ivec2 previousSize = ivec2(uTables.t.mipWidth[m - 1], uTables.t.mipHeight[m - 1]);
  const ivec2 source = min(p * 2 + ivec2((p.y & 1) ^ 1, (p.x & 1) ^ 1), previousSize - 1);
  const ivec2 previousOrigin = ivec2(uTables.t.mipOriginX[m - 1], uTables.t.mipOriginY[m - 1]);
  const ivec2 origin = ivec2(uTables.t.mipOriginX[m], uTables.t.mipOriginY[m]);
  imageStore(uAtlas, origin + p, imageLoad(uAtlas, previousOrigin + source));
}
