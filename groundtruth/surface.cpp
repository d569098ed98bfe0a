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

const Mesh& meshOf(const Scene& scene, int instance) {
  return scene.meshes[static_cast<std::size_t>(scene.instances[static_cast<std::size_t>(instance)].mesh)];
}

// The unit normal of the world triangle (w0, w1, w2), unflipped; 0 length where it has no area.
dvec3 unitNormal(const dvec3& w0, const dvec3& w1, const dvec3& w2, double& length) {
  const dvec3 n = glm::cross(w1 - w0, w2 - w0);
  length = glm::length(n);
  return length > 0.0 ? n / length : dvec3(0.0);
}

void worldCorners(const Mesh& mesh, const uvec3& tri, const dmat4& m, dvec3& w0, dvec3& w1, dvec3& w2) {
  const dvec3 p0(mesh.positions[tri.x]), p1(mesh.positions[tri.y]), p2(mesh.positions[tri.z]);
  w0 = dvec3(m * dvec4(p0, 1.0)), w1 = dvec3(m * dvec4(p1, 1.0)), w2 = dvec3(m * dvec4(p2, 1.0));
}

// Turns `normal` to face the ray; returns the cosine before the turn.
double faceRay(dvec3& normal, const dvec3& rayDirection) {
  const double cosine = glm::dot(normal, rayDirection);
  if (cosine > 0.0) normal = -normal;
  return cosine;
}

vec2 hitUv(const Mesh& mesh, const uvec3& tri, double u, double v, double w) {
  if (mesh.uvs.empty()) return vec2(0.0f);
  return static_cast<float>(w) * mesh.uvs[tri.x] + static_cast<float>(u) * mesh.uvs[tri.y] +
         static_cast<float>(v) * mesh.uvs[tri.z];
}

FacingTriangle facingTriangle(const Scene& scene, const RayHit& hit, const dmat4& toWorld,
                              const dvec3& rayDirection) {
  const Mesh& mesh = meshOf(scene, hit.instance);
  FacingTriangle f;
  f.tri = mesh.triangles[static_cast<std::size_t>(hit.primitive)];
  f.u = hit.u, f.v = hit.v, f.w = 1.0 - f.u - f.v;
  worldCorners(mesh, f.tri, toWorld, f.w0, f.w1, f.w2);
  double length = 0.0;
  f.normal = unitNormal(f.w0, f.w1, f.w2, length);
  FXT_CHECK_MSG(length > 0.0, "zero-area triangle {} of '{}' reached the tracer", hit.primitive, mesh.name);
  f.cosine = faceRay(f.normal, rayDirection);
  f.uv = hitUv(mesh, f.tri, f.u, f.v, f.w);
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

StaticNormals::StaticNormals(const RayScene& rays, std::size_t maxTriangles) {
  const Scene& scene = rays.scene();
  first_.assign(scene.instances.size(), kNone);
  std::size_t total = 0;
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    if (rays.motion(static_cast<int>(i)).steps.size() != 1) continue;  // it moves
    const std::size_t count = meshOf(scene, static_cast<int>(i)).triangles.size();
    if (total + count > maxTriangles) continue;
    first_[i] = total;
    total += count;
  }
  normals_.resize(total);
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    if (first_[i] == kNone) continue;
    const Mesh& mesh = meshOf(scene, static_cast<int>(i));
    // A static instance's frame at any time is its center frame (RayScene::instanceToWorld).
    const dmat4 toWorld = rays.instanceToWorld(static_cast<int>(i), scene.shutter.center);
    for (std::size_t p = 0; p < mesh.triangles.size(); ++p) {
      dvec3 w0, w1, w2;
      worldCorners(mesh, mesh.triangles[p], toWorld, w0, w1, w2);
      double length = 0.0;
      normals_[first_[i] + p] = unitNormal(w0, w1, w2, length);  // 0 where it has no area
    }
  }
}

const dvec3* StaticNormals::find(int instance, int primitive) const {
  const std::size_t first = first_[static_cast<std::size_t>(instance)];
  if (first == kNone) return nullptr;
  const dvec3& n = normals_[first + static_cast<std::size_t>(primitive)];
  return n == dvec3(0.0) ? nullptr : &n;  // no area: facingTriangle says so
}

vec3 shadeHit(const RayScene& rays, const StaticNormals& normals, const RayHit& hit, const dvec3& rayDirection,
              double frameTime) {
  const dvec3* n = normals.find(hit.instance, hit.primitive);
  if (!n) return shadeHit(rays, hit, rayDirection, frameTime);
  const Mesh& mesh = meshOf(rays.scene(), hit.instance);
  const uvec3& tri = mesh.triangles[static_cast<std::size_t>(hit.primitive)];
  const double u = hit.u, v = hit.v, w = 1.0 - u - v;
  dvec3 normal = *n;
  faceRay(normal, rayDirection);
  return shadeFacing(rays.scene(), hit.instance, normal, hitUv(mesh, tri, u, v, w));
}

}  // namespace fxt
