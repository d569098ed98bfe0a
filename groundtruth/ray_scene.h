// The scene in Embree: one child BVH per mesh, placed by instances. Static nodes get one
// transform; moving nodes get the time steps planMotionSteps chose over the shutter, and rays
// carry their frame time. Queries take frame time t; the mapping to Embree's [0, 1] is here.
// Queries at the shutter center (the G-buffer, the AO truth) meet the scene frozen there.
#pragma once

#include <embree3/rtcore.h>

#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/sampling.h"
#include "groundtruth/embree_device.h"
#include "groundtruth/motion_steps.h"
#include "scenes/scene.h"

namespace fxt {

struct RayHit {
  float distance = 0.0f;  // along the unit ray direction
  int instance = -1;      // index into Scene::instances (the G-buffer's object id)
  int primitive = -1;     // triangle index within the instance's mesh
  float u = 0.0f;         // barycentrics of vertices 1 and 2
  float v = 0.0f;
};

class RayScene {
 public:
  RayScene(const Scene& scene, EmbreeDevice& device);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  [[nodiscard]] std::optional<RayHit> intersect(const dvec3& origin, const dvec3& direction,
                                                double frameTime, float tnear = 0.0f,
                                                float tfar = kInfinity) const;
  [[nodiscard]] bool occluded(const dvec3& origin, const dvec3& direction, double frameTime,
                              float tnear, float tfar) const;

  // Whether Embree traces 16-wide packets natively on this CPU (AVX-512).
  [[nodiscard]] bool native16() const { return native16_; }

  // The object-to-world transform Embree uses for `instance` at frame time t, and its inverse
  // (cached at the shutter center and for static instances: this is on every hit's path).
  struct InstanceFrame {
    dmat4 toWorld;
    dmat4 toObject;
  };
  [[nodiscard]] InstanceFrame instanceFrame(int instance, double frameTime) const;
  // instanceFrame(instance, frameTime).toWorld alone, without the inverse.
  [[nodiscard]] dmat4 instanceToWorld(int instance, double frameTime) const;
  [[nodiscard]] const MotionSteps& motion(int instance) const {
    return motion_[static_cast<std::size_t>(instance)];
  }
  [[nodiscard]] const Scene& scene() const { return scene_; }
  // sceneContentHash(scene()), made on first use and kept: it reads every vertex and texel, and
  // each truth's cache key starts with it (the scene cannot change under its BVH).
  [[nodiscard]] const std::string& contentHash() const;
  // The Embree scene that answers queries at frame time t: the moving one, or at exactly the
  // shutter center the same meshes placed once by their exact center transforms. Embree's
  // motion path (time-step bounds, a quaternion blend per ray) cost 2.3-2.9x the time of a static
  // instance per AO ray on suzanne (bench/README.md), and the center is where the frame's
  // G-buffer and AO are defined; hit points were already placed by the exact center matrix.
  [[nodiscard]] RTCScene handle(double frameTime) const {
    return frameTime == scene_.shutter.center ? center_ : top_;
  }
  // The moving scene, for any frame time.
  [[nodiscard]] RTCScene movingHandle() const { return top_; }
  [[nodiscard]] bool hasFrozenCenter() const { return center_ != top_; }
  [[nodiscard]] float embreeTime(double frameTime) const;
  [[nodiscard]] double buildSeconds() const { return buildSeconds_; }

 private:
  // The instance's center frame where it holds at frameTime (a static instance, or the
  // shutter center itself); nullptr where the frame must be evaluated.
  [[nodiscard]] const InstanceFrame* cachedFrame(int instance, double frameTime) const;

  const Scene& scene_;
  EmbreeDevice& device_;
  std::vector<RTCScene> meshScenes_;
  std::vector<MotionSteps> motion_;
  std::vector<InstanceFrame> centerFrames_;  // at the shutter center, for every instance
  RTCScene top_ = nullptr;
  RTCScene center_ = nullptr;  // top_ itself when nothing moves
  double buildSeconds_ = 0.0;
  bool native16_ = false;
  mutable std::once_flag hashOnce_;
  mutable std::string contentHash_;
};

// Up to 16 rays from one origin at one time (a point's AO directions) as Embree packets:
// packets of one point's rays ran 3.8x the rays/s of single rays (bench/README.md). One
// 16-wide packet where Embree has them natively (AVX-512), else two of 8; `width` forces
// either (0: the native choice). Allocation-free: one per thread, reused for every point.
class RayPacket {
 public:
  enum class Query {
    Occluded,  // rtcOccluded: a hit within [0, tfar] reads 0, none +inf
    Distance,  // rtcIntersect: the first hit's distance in [0, tfar], or +inf
  };
  // Against `rays` as it stands at frame time t (RayScene::handle).
  RayPacket(const RayScene& rays, double frameTime, Query query, int width = 0);
  // Against any committed Embree scene (`native16`: the device has 16-wide packets).
  RayPacket(RTCScene scene, bool native16, Query query, int width = 0);

  // For the rays that follow: `origin`, Embree's time in [0, 1], and the far end along unit
  // directions.
  void setOrigin(const vec3& origin, float embreeTime, float tfar);
  // Lanes [0, count) of `directions` (count in [1, 16]); fills distances[0, count).
  void trace(const DirectionLanes& directions, int count, float* distances);
  [[nodiscard]] int width() const { return width_; }

 private:
  RTCScene scene_;
  Query query_;
  int width_;
  float tfar_ = 0.0f;
  alignas(64) int valid_[16];
  alignas(64) RTCRayHit16 packet_;  // width 16
  alignas(32) RTCRayHit8 half_[2];  // width 8: lanes 0-7 and 8-15
};

}  // namespace fxt
