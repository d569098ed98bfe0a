#include "scenes/mesh_validation.h"

#include <spdlog/spdlog.h>

#include <cmath>

#include "core/error.h"
#include "scenes/scene_limits.h"

namespace fxt {

namespace {

// Zero area, relative to the triangle's own size, so that tiny but valid triangles of a
// finely tessellated small model are kept.
bool isDegenerate(const dvec3& a, const dvec3& b, const dvec3& c) {
  const dvec3 e1 = b - a;
  const dvec3 e2 = c - a;
  const double area2 = glm::length(glm::cross(e1, e2));
  const double scale2 = std::max({glm::dot(e1, e1), glm::dot(e2, e2), glm::dot(c - b, c - b)});
  return !(area2 > 1e-12 * scale2);
}

}  // namespace

std::size_t validateMesh(Mesh& mesh, const std::string& where, DegenerateTriangles policy) {
  if (mesh.positions.empty() || mesh.triangles.empty()) {
    throw makeError("{}: mesh has no triangles", where);
  }
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    if (!isFinite(mesh.positions[i])) {
      const vec3 p = mesh.positions[i];
      throw makeError("{}: vertex {} has a non-finite position ({}, {}, {})", where, i, p.x, p.y,
                      p.z);
    }
    const vec3 a = glm::abs(mesh.positions[i]);
    if (glm::max(a.x, glm::max(a.y, a.z)) > limits::kMaxObjectCoordinate) {
      const vec3 p = mesh.positions[i];
      throw makeError("{}: vertex {} at ({}, {}, {}) is beyond |x| <= {} (object space)", where, i,
                      p.x, p.y, p.z, limits::kMaxObjectCoordinate);
    }
  }
  // Texture lookups wrap uv into [0, 1): a NaN or infinity there would index outside the texels.
  for (std::size_t i = 0; i < mesh.uvs.size(); ++i) {
    if (!std::isfinite(mesh.uvs[i].x) || !std::isfinite(mesh.uvs[i].y)) {
      throw makeError("{}: vertex {} has non-finite texture coordinates ({}, {})", where, i,
                      mesh.uvs[i].x, mesh.uvs[i].y);
    }
  }
  if (!mesh.uvs.empty() && mesh.uvs.size() != mesh.positions.size()) {
    throw makeError("{}: {} texture coordinates for {} vertices", where, mesh.uvs.size(),
                    mesh.positions.size());
  }
  const auto n = static_cast<std::uint32_t>(mesh.positions.size());
  std::vector<uvec3> kept;
  kept.reserve(mesh.triangles.size());
  std::size_t dropped = 0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const uvec3 tri = mesh.triangles[t];
    if (tri.x >= n || tri.y >= n || tri.z >= n) {
      throw makeError("{}: triangle {} has index ({}, {}, {}) past the {} vertices", where, t,
                      tri.x, tri.y, tri.z, n);
    }
    if (isDegenerate(dvec3(mesh.positions[tri.x]), dvec3(mesh.positions[tri.y]),
                     dvec3(mesh.positions[tri.z]))) {
      if (policy == DegenerateTriangles::Error) {
        throw makeError(
            "{}: triangle {} (vertices {}, {}, {}) has zero area; fix the asset or set "
            "\"degenerate_triangles\": \"drop\"",
            where, t, tri.x, tri.y, tri.z);
      }
      ++dropped;
      continue;
    }
    kept.push_back(tri);
  }
  if (dropped > 0) {
    if (kept.empty()) throw makeError("{}: every triangle has zero area", where);
    spdlog::warn("{}: dropped {} zero-area triangles of {}", where, dropped, mesh.triangles.size());
    mesh.triangles = std::move(kept);
  }
  return dropped;
}

}  // namespace fxt
