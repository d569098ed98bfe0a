#include "groundtruth/surface.h"

#include "core/error.h"

#include <cmath>

namespace fxt {

namespace {

// What every query of a hit needs: its triangle in world space, the unit normal facing the ray
// and the texture coordinates.
struct FacingTriangle {
  uvec3 tri;
  double u, v, w;
  dvec3 w0, w1, w2;
  dvec3 normal;
  double cosine;  // of the unflipped normal with the ray direction
  vec2 uv{0.0f};
};

FacingTriangle facingTriangle(const Scene& scene, const RayHit& hit, const dmat4& toWorld,
                              const dvec3& rayDirection) {
  const Instance& inst = scene.instances[static_cast<std::size_t>(hit.instance)];
  const Mesh& mesh = scene.meshes[static_cast<std::size_t>(inst.mesh)];
  FacingTriangle f;
  f.tri = mesh.triangles[static_cast<std::size_t>(hit.primitive)];
  f.u = hit.u, f.v = hit.v, f.w = 1.0 - f.u - f.v;
  const dvec3 p0(mesh.positions[f.tri.x]), p1(mesh.positions[f.tri.y]), p2(mesh.positions[f.tri.z]);
  const dmat4& m = toWorld;
  f.w0 = dvec3(m * dvec4(p0, 1.0)), f.w1 = dvec3(m * dvec4(p1, 1.0)), f.w2 = dvec3(m * dvec4(p2, 1.0));
  const dvec3 n = glm::cross(f.w1 - f.w0, f.w2 - f.w0);
  const double len = glm::length(n);
  FXT_CHECK_MSG(len > 0.0, "zero-area triangle {} of '{}' reached the tracer", hit.primitive, mesh.name);
  f.normal = n / len;
  f.cosine = glm::dot(f.normal, rayDirection);
  if (f.cosine > 0.0) f.normal = -f.normal;
  if (!mesh.uvs.empty()) {
    f.uv = static_cast<float>(f.w) * mesh.uvs[f.tri.x] + static_cast<float>(f.u) * mesh.uvs[f.tri.y] +
           static_cast<float>(f.v) * mesh.uvs[f.tri.z];
  }
  return f;
}

vec3 shadeFacing(const Scene& scene, int instance, const dvec3& normal, const vec2& uv) {
  const Instance& inst = scene.instances[static_cast<std::size_t>(instance)];
  const Material& mat =
      scene.materials[static_cast<std::size_t>(scene.meshes[static_cast<std::size_t>(inst.mesh)].material)];
  vec3 base = mat.baseColorFactor;
  if (mat.baseColorTexture >= 0) {
    base *= vec3(scene.textures[static_cast<std::size_t>(mat.baseColorTexture)].sample(uv));
  }
  const Lighting& light = scene.lighting;
  const double lambert = std::max(0.0, glm::dot(normal, light.toLight));
  return base * static_cast<float>(light.ambient + light.strength * lambert);
}

}  // namespace

SurfacePoint evaluateSurface(const RayScene& rays, const RayHit& hit, const dvec3& rayOrigin,
                             const dvec3& rayDirection, double frameTime) {
  const Scene& scene = rays.scene();
  const auto frame = rays.instanceFrame(hit.instance, frameTime);
  const FacingTriangle f = facingTriangle(scene, hit, frame.toWorld, rayDirection);
  SurfacePoint s;
  s.instance = hit.instance;
  s.primitive = hit.primitive;
  s.normal = f.normal;
  s.uv = f.uv;
  if (std::abs(f.cosine) > 1e-9) {
    const double t = glm::dot(s.normal, f.w0 - rayOrigin) / glm::dot(s.normal, rayDirection);
    s.position = rayOrigin + t * rayDirection;
    s.objectPosition = dvec3(frame.toObject * dvec4(s.position, 1.0));
  } else {  // a ray along the plane: the barycentric point is all there is
    const Instance& inst = scene.instances[static_cast<std::size_t>(hit.instance)];
    const Mesh& mesh = scene.meshes[static_cast<std::size_t>(inst.mesh)];
    s.objectPosition = f.w * dvec3(mesh.positions[f.tri.x]) + f.u * dvec3(mesh.positions[f.tri.y]) +
                       f.v * dvec3(mesh.positions[f.tri.z]);
    s.position = f.w * f.w0 + f.u * f.w1 + f.v * f.w2;
  }
  return s;
}

vec3 shade(const Scene& scene, const SurfacePoint& point) {
  return shadeFacing(scene, point.instance, point.normal, point.uv);
}

vec3 shadeHit(const RayScene& rays, const RayHit& hit, const dvec3& rayDirection, double frameTime) {
  const FacingTriangle f =
      facingTriangle(rays.scene(), hit, rays.instanceToWorld(hit.instance, frameTime), rayDirection);
  return shadeFacing(rays.scene(), hit.instance, f.normal, f.uv);
}

}  // namespace fxt
