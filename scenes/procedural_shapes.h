// Procedural meshes for manifests and tests: a floor plane, a wall quad, a box and a sphere,
// each in its own object space with uvs, counter-clockwise seen from outside.
#pragma once

#include "scenes/scene.h"

namespace fxt {

// Plane in XZ at y = 0 facing +y, centered, `size` = (x extent, z extent).
Mesh makePlane(dvec2 size);
// Quad in XY at z = 0 facing +z ("a wall"), centered, `size` = (width, height).
Mesh makeQuad(dvec2 size);
// Axis-aligned box centered at the origin with edge lengths `size`.
Mesh makeBox(dvec3 size);
// UV sphere centered at the origin; `segments` around the equator (>= 3), half as many rings.
Mesh makeSphere(double radius, int segments);

// A two-color checkerboard texture with `squares` squares per side (each 16 texels wide, so
// bilinear lookups keep the edges sharp).
Texture makeCheckerTexture(vec3 colorA, vec3 colorB, int squares);

}  // namespace fxt
