#include "scenes/procedural_shapes.h"

#include <cmath>

#include "core/error.h"

namespace fxt {

namespace {

// Adds the quad a-b-c-d (counter-clockwise from the front) with uvs (0,0)..(1,1).
void addQuad(Mesh& mesh, vec3 a, vec3 b, vec3 c, vec3 d) {
  const auto base = static_cast<std::uint32_t>(mesh.positions.size());
  mesh.positions.insert(mesh.positions.end(), {a, b, c, d});
  mesh.uvs.insert(mesh.uvs.end(), {vec2(0, 1), vec2(1, 1), vec2(1, 0), vec2(0, 0)});
  mesh.triangles.push_back({base, base + 1, base + 2});
  mesh.triangles.push_back({base, base + 2, base + 3});
}

}  // namespace

Mesh makePlane(dvec2 size) {
  Mesh mesh;
  mesh.name = "plane";
  const float x = static_cast<float>(size.x / 2);
  const float z = static_cast<float>(size.y / 2);
  addQuad(mesh, {-x, 0, z}, {x, 0, z}, {x, 0, -z}, {-x, 0, -z});
  return mesh;
}

Mesh makeQuad(dvec2 size) {
  Mesh mesh;
  mesh.name = "quad";
  const float x = static_cast<float>(size.x / 2);
  const float y = static_cast<float>(size.y / 2);
  addQuad(mesh, {-x, -y, 0}, {x, -y, 0}, {x, y, 0}, {-x, y, 0});
  return mesh;
}

Mesh makeBox(dvec3 size) {
  Mesh mesh;
  mesh.name = "box";
  const vec3 h = vec3(size) * 0.5f;
  // Corners named by sign: p = +, n = -, in x y z order.
  const vec3 nnn{-h.x, -h.y, -h.z}, pnn{h.x, -h.y, -h.z}, ppn{h.x, h.y, -h.z}, npn{-h.x, h.y, -h.z};
  const vec3 nnp{-h.x, -h.y, h.z}, pnp{h.x, -h.y, h.z}, ppp{h.x, h.y, h.z}, npp{-h.x, h.y, h.z};
  addQuad(mesh, nnp, pnp, ppp, npp);  // +z
  addQuad(mesh, pnn, nnn, npn, ppn);  // -z
  addQuad(mesh, pnp, pnn, ppn, ppp);  // +x
  addQuad(mesh, nnn, nnp, npp, npn);  // -x
  addQuad(mesh, npp, ppp, ppn, npn);  // +y
  addQuad(mesh, nnn, pnn, pnp, nnp);  // -y
  return mesh;
}

Mesh makeSphere(double radius, int segments) {
  FXT_CHECK_GE(segments, 3);
  Mesh mesh;
  mesh.name = "sphere";
  const int rings = std::max(2, segments / 2);
  for (int r = 0; r <= rings; ++r) {
    const double theta = kPi * r / rings;  // 0 at +y
    for (int s = 0; s <= segments; ++s) {
      const double phi = 2 * kPi * s / segments;
      const dvec3 p{std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi)};
      mesh.positions.push_back(vec3(p * radius));
      mesh.uvs.push_back(vec2(static_cast<float>(s) / static_cast<float>(segments),
                              static_cast<float>(r) / static_cast<float>(rings)));
    }
  }
  const auto row = static_cast<std::uint32_t>(segments + 1);
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      const auto a = static_cast<std::uint32_t>(r) * row + static_cast<std::uint32_t>(s);
      const auto b = a + row;
      // The pole rows collapse to a point: emit only their non-degenerate triangle.
      if (r != 0) mesh.triangles.push_back({a, b, a + 1});
      if (r != rings - 1) mesh.triangles.push_back({a + 1, b, b + 1});
    }
  }
  return mesh;
}

Texture makeCheckerTexture(vec3 colorA, vec3 colorB, int squares) {
  FXT_CHECK_GE(squares, 1);
  constexpr int kTexelsPerSquare = 16;
  Texture tex;
  tex.name = "checker";
  tex.width = tex.height = squares * kTexelsPerSquare;
  tex.texels.resize(static_cast<std::size_t>(tex.width) * static_cast<std::size_t>(tex.height));
  for (int y = 0; y < tex.height; ++y) {
    for (int x = 0; x < tex.width; ++x) {
      const bool odd = ((x / kTexelsPerSquare) + (y / kTexelsPerSquare)) % 2 != 0;
      tex.texels[static_cast<std::size_t>(y * tex.width + x)] = vec4(odd ? colorB : colorA, 1.0f);
    }
  }
  return tex;
}

}  // namespace fxt
