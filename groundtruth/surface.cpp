#include "groundtruth/surface.h"

#include "core/error.h"

#include <cmath>

namespace fxt {

SurfacePoint evaluateSurface(const RayScene& rays, const RayHit& hit, const dvec3& rayOrigin,
                             const dvec3& rayDirection, double frameTime) {
  const Scene& scene = rays.scene();
  const Instance& inst = scene.instances[static_cast<std::size_t>(hit.instance)];
  const Mesh& mesh = scene.meshes[static_cast<std::size_t>(inst.mesh)];
  const uvec3 tri = mesh.triangles[static_cast<std::size_t>(hit.primitive)];
  const double u = hit.u, v = hit.v, w = 1.0 - u - v;
  const dvec3 p0(mesh.positions[tri.x]), p1(mesh.positions[tri.y]), p2(mesh.positions[tri.z]);

  SurfacePoint s;
  s.instance = hit.instance;
  s.primitive = hit.primitive;
  const auto frame = rays.instanceFrame(hit.instance, frameTime);
  const dmat4& m = frame.toWorld;
  const dvec3 w0(m * dvec4(p0, 1.0)), w1(m * dvec4(p1, 1.0)), w2(m * dvec4(p2, 1.0));
  const dvec3 n = glm::cross(w1 - w0, w2 - w0);
  const double len = glm::length(n);
  FXT_CHECK_MSG(len > 0.0, "zero-area triangle {} of '{}' reached the tracer", hit.primitive, mesh.name);
  s.normal = n / len;
  const double cosine = glm::dot(s.normal, rayDirection);
  if (cosine > 0.0) s.normal = -s.normal;
  if (std::abs(cosine) > 1e-9) {
    const double t = glm::dot(s.normal, w0 - rayOrigin) / glm::dot(s.normal, rayDirection);
    s.position = rayOrigin + t * rayDirection;
    s.objectPosition = dvec3(frame.toObject * dvec4(s.position, 1.0));
  } else {  // a ray along the plane: the barycentric point is all there is
    s.objectPosition = w * p0 + u * p1 + v * p2;
    s.position = w * w0 + u * w1 + v * w2;
  }
  if (!mesh.uvs.empty()) {
    s.uv = static_cast<float>(w) * mesh.uvs[tri.x] + static_cast<float>(u) * mesh.uvs[tri.y] +
           static_cast<float>(v) * mesh.uvs[tri.z];
  }
  return s;
}

vec3 shade(const Scene& scene, const SurfacePoint& point) {
  const Instance& inst = scene.instances[static_cast<std::size_t>(point.instance)];
  const Material& mat =
      scene.materials[static_cast<std::size_t>(scene.meshes[static_cast<std::size_t>(inst.mesh)].material)];
  vec3 base = mat.baseColorFactor;
  if (mat.baseColorTexture >= 0) {
    base *= vec3(scene.textures[static_cast<std::size_t>(mat.baseColorTexture)].sample(point.uv));
  }
  const Lighting& light = scene.lighting;
  const double lambert = std::max(0.0, glm::dot(point.normal, light.toLight));
  return base * static_cast<float>(light.ambient + light.strength * lambert);
}

}  // namespace fxt
