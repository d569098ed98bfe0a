// Pass 3 of 4: the largest TileMax velocity over each tile's 3 x 3 neighborhood: a conservative
// bound on every velocity that can reach a pixel of the tile, since none is longer than a tile.
#version 460
#extension GL_GOOGLE_include_directive : require

#include "motion_blur_common.glsl"

layout(local_size_x = FXT_MB_GROUP_SIZE, local_size_y = FXT_MB_GROUP_SIZE) in;

layout(set = 0, binding = 0, rg32f) uniform readonly image2D uTileMax;      // px
layout(set = 0, binding = 1, rg32f) uniform writeonly image2D uNeighborMax;  // px

void main() {
  const ivec2 tile = ivec2(gl_GlobalInvocationID.xy);
  if (tile.x >= pc.c.tilesX || tile.y >= pc.c.tilesY) return;

  // Tiles outside the image are skipped; ties go to the first in row-major order (dy, then dx).
  vec2 best = vec2(0.0);
  float bestSpeed2 = -1.0;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      const ivec2 t = tile + ivec2(dx, dy);
      if (t.x < 0 || t.y < 0 || t.x >= pc.c.tilesX || t.y >= pc.c.tilesY) continue;
      const vec2 v = imageLoad(uTileMax, t).xy;
      const float s2 = speedSquared(v);
      if (s2 > bestSpeed2) {
        best = v;
        bestSpeed2 = s2;
      }
    }
  }
  imageStore(uNeighborMax, tile, vec4(best, 0.0, 0.0));
}
