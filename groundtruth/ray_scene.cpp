#include "groundtruth/ray_scene.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstring>

#include "core/error.h"
#include "core/timer.h"
#include "scenes/scene_hash.h"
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

// The exact affine matrix, no decomposition round trip.
void setStaticTransform(RTCGeometry geom, const dmat4& toWorld) {
  const glm::mat4 m(toWorld);
  float xfm[12];
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 3; ++r) xfm[c * 3 + r] = m[c][r];
  rtcSetGeometryTransform(geom, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, xfm);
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

const std::string& RayScene::contentHash() const {
  std::call_once(hashOnce_, [this] { contentHash_ = sceneContentHash(scene_); });
  return contentHash_;
}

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
      setStaticTransform(geom, center);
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
  center_ = top_;
  const bool anyMoving = std::any_of(motion_.begin(), motion_.end(), [](const MotionSteps& m) { return m.steps.size() > 1; });
  if (anyMoving) {
    center_ = rtcNewScene(device.handle());
    rtcSetSceneFlags(center_, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(center_, RTC_BUILD_QUALITY_HIGH);
    for (std::size_t i = 0; i < scene.instances.size(); ++i) {
      RTCGeometry geom = rtcNewGeometry(device.handle(), RTC_GEOMETRY_TYPE_INSTANCE);
      rtcSetGeometryInstancedScene(geom, meshScenes_[static_cast<std::size_t>(scene.instances[i].mesh)]);
      setStaticTransform(geom, centerFrames_[i].toWorld);
      rtcCommitGeometry(geom);
      rtcAttachGeometryByID(center_, geom, static_cast<unsigned>(i));
      rtcReleaseGeometry(geom);
    }
    rtcCommitScene(center_);
    device.check("building the scene BVH at the shutter center");
  }
  native16_ = rtcGetDeviceProperty(device.handle(), RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED) != 0;
  buildSeconds_ = watch.seconds();
}

RayScene::~RayScene() {
  if (center_ && center_ != top_) rtcReleaseScene(center_);
  if (top_) rtcReleaseScene(top_);
  for (RTCScene s : meshScenes_) rtcReleaseScene(s);
}

float RayScene::embreeTime(double frameTime) const {
  const double open = scene_.shutter.open();
  const double exposure = scene_.shutter.exposure;
  if (!(exposure > 0.0)) return 0.5f;
  return static_cast<float>(std::clamp((frameTime - open) / exposure, 0.0, 1.0));
}

const RayScene::InstanceFrame* RayScene::cachedFrame(int instance, double frameTime) const {
  const bool cached = motion(instance).steps.size() == 1 || frameTime == scene_.shutter.center;
  return cached ? &centerFrames_[static_cast<std::size_t>(instance)] : nullptr;
}

RayScene::InstanceFrame RayScene::instanceFrame(int instance, double frameTime) const {
  if (const InstanceFrame* frame = cachedFrame(instance, frameTime)) return *frame;
  const dmat4 toWorld = motion(instance).at(frameTime);
  return {toWorld, glm::inverse(toWorld)};
}

dmat4 RayScene::instanceToWorld(int instance, double frameTime) const {
  if (const InstanceFrame* frame = cachedFrame(instance, frameTime)) return frame->toWorld;
  return motion(instance).at(frameTime);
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
  rtcIntersect1(handle(frameTime), &context, &rh);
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
  rtcOccluded1(handle(frameTime), &context, &ray);
  return ray.tfar < 0.0f;  // Embree sets tfar to -inf on a hit
}

}  // namespace fxt

namespace fxt {

RayPacket::RayPacket(const RayScene& rays, double frameTime, Query query, int width)
    : RayPacket(rays.handle(frameTime), rays.native16(), query, width) {}

RayPacket::RayPacket(RTCScene scene, bool native16, Query query, int width)
    : scene_(scene), query_(query), width_(width) {
  if (width_ == 0) width_ = native16 ? 16 : 8;
  FXT_CHECK(width_ == 8 || width_ == 16);
  std::memset(&packet_, 0, sizeof packet_);
  std::memset(&half_, 0, sizeof half_);
  for (int k = 0; k < 16; ++k) {
    packet_.ray.mask[k] = ~0u;
    packet_.ray.id[k] = static_cast<unsigned>(k);
  }
  for (RTCRayHit8& h : half_) {
    for (int k = 0; k < 8; ++k) h.ray.mask[k] = ~0u, h.ray.id[k] = static_cast<unsigned>(k);
  }
}

void RayPacket::setOrigin(const vec3& origin, float time, float tfar) {
  for (int k = 0; k < 16; ++k) {
    packet_.ray.org_x[k] = origin.x, packet_.ray.org_y[k] = origin.y, packet_.ray.org_z[k] = origin.z;
    packet_.ray.time[k] = time;
  }
  for (RTCRayHit8& h : half_) {
    for (int k = 0; k < 8; ++k) {
      h.ray.org_x[k] = origin.x, h.ray.org_y[k] = origin.y, h.ray.org_z[k] = origin.z;
      h.ray.time[k] = time;
    }
  }
  tfar_ = tfar;
}

void RayPacket::trace(const DirectionLanes& d, int count, float* distances) {
  FXT_CHECK(count >= 1 && count <= 16);
  for (int k = 0; k < 16; ++k) valid_[k] = k < count ? -1 : 0;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  const bool occluded = query_ == Query::Occluded;
  if (width_ == 16) {
    RTCRayHit16& p = packet_;
    std::memcpy(p.ray.dir_x, d.x, sizeof d.x);
    std::memcpy(p.ray.dir_y, d.y, sizeof d.y);
    std::memcpy(p.ray.dir_z, d.z, sizeof d.z);
    for (int k = 0; k < 16; ++k) p.ray.tfar[k] = tfar_, p.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
    if (occluded) {
      rtcOccluded16(valid_, scene_, &context, &p.ray);
    } else {
      rtcIntersect16(valid_, scene_, &context, &p);
    }
    for (int k = 0; k < count; ++k) {
      // Embree sets tfar to -inf for an occluded ray.
      distances[k] = occluded ? (p.ray.tfar[k] < 0.0f ? 0.0f : kInfinity)
                              : (p.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID ? kInfinity : p.ray.tfar[k]);
    }
    return;
  }
  for (int h = 0; h < 2 && 8 * h < count; ++h) {
    RTCRayHit8& p = half_[h];
    std::memcpy(p.ray.dir_x, d.x + 8 * h, sizeof p.ray.dir_x);
    std::memcpy(p.ray.dir_y, d.y + 8 * h, sizeof p.ray.dir_y);
    std::memcpy(p.ray.dir_z, d.z + 8 * h, sizeof p.ray.dir_z);
    for (int k = 0; k < 8; ++k) p.ray.tfar[k] = tfar_, p.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
    if (occluded) {
      rtcOccluded8(valid_ + 8 * h, scene_, &context, &p.ray);
    } else {
      rtcIntersect8(valid_ + 8 * h, scene_, &context, &p);
    }
    for (int k = 0; k < 8 && 8 * h + k < count; ++k) {
      distances[8 * h + k] = occluded ? (p.ray.tfar[k] < 0.0f ? 0.0f : kInfinity)
                                      : (p.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID ? kInfinity : p.ray.tfar[k]);
    }
  }
}

}  // namespace fxt
