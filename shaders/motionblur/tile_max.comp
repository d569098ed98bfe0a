// Pass 2 of 4: the largest velocity (by length, decoded from the 0..1 encode) of each
// tileSize x tileSize tile. Tiles on the right and bottom edges cover what is left of the image.
#version 460
#extension GL_GOOGLE_include_directive : require

#include "motion_blur_common.glsl"

layout(local_size_x = FXT_MB_GROUP_SIZE, local_size_y = FXT_MB_GROUP_SIZE) in;

layout(set = 0, binding = 0, rgba32f) uniform readonly image2D uPacked;
layout(set = 0, binding = 1, rg32f) uniform writeonly image2D uTileMax;  // px

void main() {
  const ivec2 tile = ivec2(gl_GlobalInvocationID.xy);
  if (tile.x >= pc.c.tilesX || tile.y >= pc.c.tilesY) return;

  const ivec2 first = tile * pc.c.tileSize;
  const ivec2 end = min(first + pc.c.tileSize, ivec2(pc.c.width, pc.c.height));
  // Strictly greater wins, so ties go to the first pixel in row-major order, as in the twin.
  vec2 best = vec2(0.0);
  float bestSpeed2 = -1.0;
  for (int y = first.y; y < end.y; ++y) {
    for (int x = first.x; x < end.x; ++x) {
      const vec2 v = decodeVelocity(imageLoad(uPacked, ivec2(x, y)).xy, pc.c.maxRadius);
      const float s2 = speedSquared(v);
      if (s2 > bestSpeed2) {
        best = v;
        bestSpeed2 = s2;
      }
    }
  }
  imageStore(uTileMax, tile, vec4(best, 0.0, 0.0));
}
