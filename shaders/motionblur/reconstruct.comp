// Pass 4 of 4: the reconstruction gather (McGuire et al. 2012 as the seed tunes it). Taps along
// the neighborhood velocity v_N both ways, every other one along the pixel's own velocity v_C;
// each tap is weighed as foreground (cone of its own speed), background (cone of the center's
// speed) and mutually blurry (cylinders of both), and the weighted sum is renormalized.
#version 460
#extension GL_GOOGLE_include_directive : require

#include "motion_blur_common.glsl"

layout(local_size_x = FXT_MB_GROUP_SIZE, local_size_y = FXT_MB_GROUP_SIZE) in;

layout(set = 0, binding = 0, rgba32f) uniform readonly image2D uColor;
layout(set = 0, binding = 1, rgba32f) uniform readonly image2D uPacked;
layout(set = 0, binding = 2, rg32f) uniform readonly image2D uNeighborMax;  // px, per tile
layout(set = 0, binding = 3, rgba32f) uniform writeonly image2D uOutput;

void main() {
  const ivec2 x = ivec2(gl_GlobalInvocationID.xy);
  if (x.x >= pc.c.width || x.y >= pc.c.height) return;

  const vec3 colorX = sanitizeColor(imageLoad(uColor, x).rgb);
  const vec2 vN = imageLoad(uNeighborMax, x / pc.c.tileSize).xy;
  // The seed's "branch on velocity": nothing in reach moves visibly, so no gather.
  if (kBranchOnVelocity && speedSquared(vN) <= kMbStillSpeed * kMbStillSpeed) {
    imageStore(uOutput, x, vec4(colorX, 1.0));
    return;
  }

  const vec4 packedX = imageLoad(uPacked, x);
  const vec2 vC = decodeVelocity(packedX.xy, pc.c.maxRadius);
  const float zX = packedX.z;
  const float speedC = max(length(vC), kMbMinSpeed);
  // Sampling along a v_C shorter than the speed floor would only re-read the center.
  const bool centerMoves = speedSquared(vC) > kMbMinSpeed * kMbMinSpeed;

  float weight = pc.c.centerWeight / speedC;
  vec3 sum = colorX * weight;
  const float j = jitter(x);
  const int middle = (kTaps - 1) / 2;
  for (int i = 0; i < kTaps; ++i) {
    if (i == middle) continue;
    // Rank 1, 3, ... from the center follow v_N, rank 2, 4, ... follow v_C (when it moves), so
    // both directions are sampled on both sides and tile edges do not show.
    const bool alongCenter = kAlternateVelocities && centerMoves && ((abs(i - middle) & 1) == 0);
    const vec2 v = alongCenter ? vC : vN;
    const ivec2 y = tapTexel(x, v, tapPosition(i, j));
    const float d = length(vec2(y - x));

    const vec4 packedY = imageLoad(uPacked, y);
    const float speedY = max(length(decodeVelocity(packedY.xy, pc.c.maxRadius)), kMbMinSpeed);
    const float zY = packedY.z;
    const float inFront = softDepthCompare(zY, zX);  // Y in front of X
    const float behind = softDepthCompare(zX, zY);   // Y behind X
    // Foreground: a blurry Y in front reaches X over its own speed. Background: a Y behind is
    // seen through X as far as X's speed uncovers it (the seed's |v_C| denominator). Mutually
    // blurry: both move far enough to overlap.
    const float alpha = inFront * cone(d, speedY) + behind * cone(d, speedC) +
                        kMbMutuallyBlurryWeight * cylinder(d, speedY) * cylinder(d, speedC);
    weight += alpha;
    sum += alpha * sanitizeColor(imageLoad(uColor, y).rgb);
  }
  imageStore(uOutput, x, vec4(sum / weight, 1.0));
}
