// Pass 2 (normals derived from depth, for renderers without a G-buffer normal): the face normal
// of the reconstructed surface. Along each axis it takes the neighbor whose depth is closer to
// the center's, so a depth edge does not tilt the normal (the seed: "some artifacts, lessened by
// the blur"); without a usable neighbor on an axis (border, sky) the normal faces the camera.
#version 460
#extension GL_GOOGLE_include_directive : require

#include "ao_common.glsl"

layout(local_size_x = FXT_AO_GROUP_SIZE, local_size_y = FXT_AO_GROUP_SIZE) in;

layout(set = 0, binding = 0, r32f) uniform readonly image2D uAtlas;       // level 0: camera-space z
layout(set = 0, binding = 1, rgba32f) uniform writeonly image2D uNormals; // xyz unit, w 0

float depthAt(ivec2 q) {
  if (q.x < 0 || q.y < 0 || q.x >= pc.c.width || q.y >= pc.c.height) return kAoSkyDepth;
  return imageLoad(uAtlas, q).x;
}

// The tangent along `axis` at p: towards the neighbor on the side with the smaller depth jump
// (ties: the + side), from the lower-coordinate point to the higher one. False if neither
// neighbor is a surface.
bool tangent(ivec2 p, float z, vec3 center, ivec2 axis, out vec3 t) {
  const float zMinus = depthAt(p - axis);
  const float zPlus = depthAt(p + axis);
  const bool hasMinus = !isSky(zMinus);
  const bool hasPlus = !isSky(zPlus);
  precise float jumpMinus = abs(z - zMinus);
  precise float jumpPlus = abs(zPlus - z);
  if (hasPlus && (!hasMinus || jumpPlus <= jumpMinus)) {
    precise vec3 d = reconstructPosition(p + axis, zPlus) - center;
    t = d;
    return true;
  }
  if (hasMinus) {
    precise vec3 d = center - reconstructPosition(p - axis, zMinus);
    t = d;
    return true;
  }
  t = vec3(0.0);
  return false;
}

void main() {
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (p.x >= pc.c.width || p.y >= pc.c.height) return;
  const float z = imageLoad(uAtlas, p).x;
  vec3 n = vec3(0.0, 0.0, 1.0);
  if (!isSky(z)) {
    const vec3 center = reconstructPosition(p, z);
    vec3 tx, ty;
    if (tangent(p, z, center, ivec2(1, 0), tx) && tangent(p, z, center, ivec2(0, 1), ty)) {
      // Rows grow downwards, so tx x ty points away from the camera for a surface facing it.
      precise vec3 away = vec3(tx.y * ty.z - tx.z * ty.y, tx.z * ty.x - tx.x * ty.z, tx.x * ty.y - tx.y * ty.x);
      n = safeNormalize(-away);
      // A surface seen at all faces the camera: flip a normal that came out facing away.
      precise float facing = n.x * center.x + n.y * center.y + n.z * center.z;
      if (facing > 0.0) n = -n;
    }
  }
  imageStore(uNormals, p, vec4(n, 0.0));
}
