// The scene in Embree: one child BVH per mesh, placed by instances. Static nodes get one
// transform; moving nodes get the time steps planMotionSteps chose over the shutter, and rays
// carry their frame time. Queries take frame time t; the mapping to Embree's [0, 1] is here.
#pragma once

#include <embree3/rtcore.h>

#include <optional>
#include <span>
#include <vector>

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

  // Many rays from one origin (AO's directions around a point), traced as packets of 8:
  // measured 3.8x the rays/s of single rays on these rays (bench/README.md). Each distance is
  // the first hit's in [tnear, tfar], or +inf; occludedFrom only tells hit (0) from none.
  void distancesFrom(const dvec3& origin, std::span<const dvec3> directions, double frameTime,
                     float tnear, float tfar, std::span<double> distances) const;
  void occludedFrom(const dvec3& origin, std::span<const dvec3> directions, double frameTime,
                    float tnear, float tfar, std::span<double> distances) const;

  // The object-to-world transform Embree uses for `instance` at frame time t, and its inverse
  // (cached at the shutter center and for static instances: this is on every hit's path).
  struct InstanceFrame {
    dmat4 toWorld;
    dmat4 toObject;
  };
  [[nodiscard]] InstanceFrame instanceFrame(int instance, double frameTime) const;
  [[nodiscard]] const MotionSteps& motion(int instance) const {
    return motion_[static_cast<std::size_t>(instance)];
  }
  [[nodiscard]] const Scene& scene() const { return scene_; }
  [[nodiscard]] RTCScene handle() const { return top_; }
  [[nodiscard]] float embreeTime(double frameTime) const;
  [[nodiscard]] double buildSeconds() const { return buildSeconds_; }

 private:
  const Scene& scene_;
  EmbreeDevice& device_;
  std::vector<RTCScene> meshScenes_;
  std::vector<MotionSteps> motion_;
  std::vector<InstanceFrame> centerFrames_;  // at the shutter center, for every instance
  RTCScene top_ = nullptr;
  double buildSeconds_ = 0.0;
};

}  // namespace fxt
