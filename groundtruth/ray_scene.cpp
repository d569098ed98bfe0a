#include "groundtruth/ray_scene.h"

#include <spdlog/spdlog.h>

#include <cstring>

#include "core/error.h"
#include "core/timer.h"
#include "scenes/scene_limits.h"

namespace fxt {

namespace {

RTCQuaternionDecomposition toEmbree(const DecomposedTransform& d) {
  RTCQuaternionDecomposition q;
  rtcInitQuaternionDecomposition(&q);
  const glm::dmat3& u = d.upper;
  rtcQuaternionDecompositionSetScale(&q, static_cast<float>(u[0][0]), static_cast<float>(u[1][1]),
                                     static_cast<float>(u[2][2]));
  rtcQuaternionDecompositionSetSkew(&q, static_cast<float>(u[1][0]), static_cast<float>(u[2][0]),
                                    static_cast<float>(u[2][1]));
  rtcQuaternionDecompositionSetQuaternion(&q, static_cast<float>(d.rotation.w),
                                          static_cast<float>(d.rotation.x),
                                          static_cast<float>(d.rotation.y),
                                          static_cast<float>(d.rotation.z));
  rtcQuaternionDecompositionSetTranslation(&q, static_cast<float>(d.translation.x),
                                           static_cast<float>(d.translation.y),
                                           static_cast<float>(d.translation.z));
  return q;
}

RTCScene buildMeshScene(RTCDevice device, const Mesh& mesh) {
  RTCScene scene = rtcNewScene(device);
  rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.positions.size()));
  auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), mesh.triangles.size()));
  if (!vertices || !indices) {
    rtcReleaseGeometry(geom);
    rtcReleaseScene(scene);
    return nullptr;
  }
  std::memcpy(vertices, mesh.positions.data(), mesh.positions.size() * sizeof(vec3));
  std::memcpy(indices, mesh.triangles.data(), mesh.triangles.size() * sizeof(uvec3));
  rtcCommitGeometry(geom);
  rtcAttachGeometryByID(scene, geom, 0);
  rtcReleaseGeometry(geom);
  rtcCommitScene(scene);
  return scene;
}

void bounds(const Mesh& mesh, dvec3& lo, dvec3& hi) {
  lo = dvec3(std::numeric_limits<double>::max());
  hi = -lo;
  for (const auto& p : mesh.positions) {
    lo = glm::min(lo, dvec3(p));
    hi = glm::max(hi, dvec3(p));
  }
}

}  // namespace

RayScene::RayScene(const Scene& scene, EmbreeDevice& device) : scene_(scene), device_(device) {
  // The last line before float32 Embree: the loaders checked this, but a scene made in code or a
  // shutter changed after loading (truth mb --exposure) has not been.
  limits::checkSceneMagnitudes(scene, fmt::format("scene '{}'", scene.name));
  Stopwatch watch;
  static_assert(sizeof(vec3) == 3 * sizeof(float) && sizeof(uvec3) == 3 * sizeof(unsigned));
  for (const auto& mesh : scene.meshes) {
    RTCScene s = buildMeshScene(device.handle(), mesh);
    meshScenes_.push_back(s);
    device.check(("building the BVH of mesh '" + mesh.name + "'").c_str());
    FXT_CHECK(s != nullptr);
  }
  top_ = rtcNewScene(device.handle());
  rtcSetSceneFlags(top_, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(top_, RTC_BUILD_QUALITY_HIGH);
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    const Instance& inst = scene.instances[i];
    const Mesh& mesh = scene.meshes[static_cast<std::size_t>(inst.mesh)];
    dvec3 lo, hi;
    bounds(mesh, lo, hi);
    motion_.push_back(planMotionSteps(scene, inst.node, lo, hi));
    const MotionSteps& steps = motion_.back();

    RTCGeometry geom = rtcNewGeometry(device.handle(), RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(geom, meshScenes_[static_cast<std::size_t>(inst.mesh)]);
    rtcSetGeometryTimeStepCount(geom, static_cast<unsigned>(steps.steps.size()));
    const dmat4 center = scene.worldTransform(inst.node, scene.shutter.center);
    centerFrames_.push_back({center, glm::inverse(center)});
    if (steps.steps.size() == 1) {
      // Static: the exact affine matrix, no decomposition round trip.
      const glm::mat4 m(center);
      float xfm[12];
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 3; ++r) xfm[c * 3 + r] = m[c][r];
      rtcSetGeometryTransform(geom, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, xfm);
    } else {
      for (std::size_t k = 0; k < steps.steps.size(); ++k) {
        const RTCQuaternionDecomposition q = toEmbree(steps.steps[k]);
        rtcSetGeometryTransformQuaternion(geom, static_cast<unsigned>(k), &q);
      }
      spdlog::debug("instance '{}': {} time steps (max deviation {:.3g} m)", inst.name,
                    steps.steps.size(), steps.maxDeviation);
    }
    rtcCommitGeometry(geom);
    rtcAttachGeometryByID(top_, geom, static_cast<unsigned>(i));
    rtcReleaseGeometry(geom);
  }
  rtcCommitScene(top_);
  device.check("building the scene BVH");
  buildSeconds_ = watch.seconds();
}

RayScene::~RayScene() {
  if (top_) rtcReleaseScene(top_);
  for (RTCScene s : meshScenes_) rtcReleaseScene(s);
}

float RayScene::embreeTime(double frameTime) const {
  const double open = scene_.shutter.open();
  const double exposure = scene_.shutter.exposure;
  if (!(exposure > 0.0)) return 0.5f;
  return static_cast<float>(std::clamp((frameTime - open) / exposure, 0.0, 1.0));
}

RayScene::InstanceFrame RayScene::instanceFrame(int instance, double frameTime) const {
  const MotionSteps& m = motion(instance);
  if (m.steps.size() == 1 || frameTime == scene_.shutter.center) {
    return centerFrames_[static_cast<std::size_t>(instance)];
  }
  const dmat4 toWorld = m.at(frameTime);
  return {toWorld, glm::inverse(toWorld)};
}

std::optional<RayHit> RayScene::intersect(const dvec3& origin, const dvec3& direction,
                                          double frameTime, float tnear, float tfar) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  rh.ray.org_x = static_cast<float>(origin.x);
  rh.ray.org_y = static_cast<float>(origin.y);
  rh.ray.org_z = static_cast<float>(origin.z);
  rh.ray.dir_x = static_cast<float>(direction.x);
  rh.ray.dir_y = static_cast<float>(direction.y);
  rh.ray.dir_z = static_cast<float>(direction.z);
  rh.ray.tnear = tnear;
  rh.ray.tfar = tfar;
  rh.ray.time = embreeTime(frameTime);
  rh.ray.mask = ~0u;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(top_, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  RayHit hit;
  hit.distance = rh.ray.tfar;
  hit.instance = static_cast<int>(rh.hit.instID[0]);
  hit.primitive = static_cast<int>(rh.hit.primID);
  hit.u = rh.hit.u;
  hit.v = rh.hit.v;
  return hit;
}

bool RayScene::occluded(const dvec3& origin, const dvec3& direction, double frameTime, float tnear,
                        float tfar) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay ray;
  ray.org_x = static_cast<float>(origin.x);
  ray.org_y = static_cast<float>(origin.y);
  ray.org_z = static_cast<float>(origin.z);
  ray.dir_x = static_cast<float>(direction.x);
  ray.dir_y = static_cast<float>(direction.y);
  ray.dir_z = static_cast<float>(direction.z);
  ray.tnear = tnear;
  ray.tfar = tfar;
  ray.time = embreeTime(frameTime);
  ray.mask = ~0u;
  ray.id = 0;
  ray.flags = 0;
  rtcOccluded1(top_, &context, &ray);
  return ray.tfar < 0.0f;  // Embree sets tfar to -inf on a hit
}

}  // namespace fxt

namespace fxt {

namespace {

template <typename Packet>
void fillPacket(Packet& p, int valid[8], const dvec3& origin, std::span<const dvec3> directions,
                std::size_t first, float time, float tnear, float tfar) {
  for (std::size_t k = 0; k < 8; ++k) {
    const std::size_t i = first + k;
    const bool active = i < directions.size();
    valid[k] = active ? -1 : 0;
    const dvec3 d = active ? directions[i] : dvec3(0, 0, 1);
    p.org_x[k] = static_cast<float>(origin.x);
    p.org_y[k] = static_cast<float>(origin.y);
    p.org_z[k] = static_cast<float>(origin.z);
    p.dir_x[k] = static_cast<float>(d.x);
    p.dir_y[k] = static_cast<float>(d.y);
    p.dir_z[k] = static_cast<float>(d.z);
    p.tnear[k] = tnear;
    p.tfar[k] = tfar;
    p.time[k] = time;
    p.mask[k] = ~0u;
    p.id[k] = static_cast<unsigned>(k);
    p.flags[k] = 0;
  }
}

}  // namespace

void RayScene::distancesFrom(const dvec3& origin, std::span<const dvec3> directions,
                             double frameTime, float tnear, float tfar,
                             std::span<double> distances) const {
  FXT_CHECK_EQ(directions.size(), distances.size());
  const float time = embreeTime(frameTime);
  for (std::size_t first = 0; first < directions.size(); first += 8) {
    alignas(32) RTCRayHit8 packet;
    alignas(32) int valid[8];
    fillPacket(packet.ray, valid, origin, directions, first, time, tnear, tfar);
    for (int k = 0; k < 8; ++k) packet.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    rtcIntersect8(valid, top_, &context, &packet);
    for (std::size_t k = 0; k < 8 && first + k < directions.size(); ++k) {
      distances[first + k] = packet.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID
                                 ? static_cast<double>(kInfinity)
                                 : static_cast<double>(packet.ray.tfar[k]);
    }
  }
}

void RayScene::occludedFrom(const dvec3& origin, std::span<const dvec3> directions,
                            double frameTime, float tnear, float tfar,
                            std::span<double> distances) const {
  FXT_CHECK_EQ(directions.size(), distances.size());
  const float time = embreeTime(frameTime);
  for (std::size_t first = 0; first < directions.size(); first += 8) {
    alignas(32) RTCRay8 packet;
    alignas(32) int valid[8];
    fillPacket(packet, valid, origin, directions, first, time, tnear, tfar);
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    rtcOccluded8(valid, top_, &context, &packet);
    for (std::size_t k = 0; k < 8 && first + k < directions.size(); ++k) {
      // Embree sets tfar to -inf for an occluded ray.
      distances[first + k] = packet.tfar[k] < 0.0f ? 0.0 : static_cast<double>(kInfinity);
    }
  }
}

}  // namespace fxt
