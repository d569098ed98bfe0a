// The height field of heightfield_ao.h as Embree triangles, so its rays are traced instead of
// marched. The occluder is, in every pixel's view frustum, the space behind that pixel's
// tangent plane by more than its ray offset. Its boundary is each pixel's plane across its
// frustum (a quad through the four corner rays) and, on the side planes between neighbours,
// the walls where one is behind its plane and the other is not (between the two pixels'
// lines there). A ray's first crossing of that boundary is where it first goes behind the
// plane of the pixel it projects into: what the march samples every half pixel, without the
// sampling. Sky has no occluder; beyond the screen the ray is open.
#pragma once

#include <embree3/rtcore.h>

#include "core/image.h"
#include "groundtruth/embree_device.h"
#include "groundtruth/pinhole_camera.h"

namespace fxt {

class HeightFieldMesh {
 public:
  // `reach`: the largest distance a ray will be asked about (the largest AO radius). Planes
  // are cut off at a depth no such ray reaches from any visible point.
  HeightFieldMesh(const Image& gbuffer, const PinholeCamera& camera, double reach);
  ~HeightFieldMesh();
  HeightFieldMesh(const HeightFieldMesh&) = delete;
  HeightFieldMesh& operator=(const HeightFieldMesh&) = delete;

  [[nodiscard]] RTCScene handle() const { return scene_; }
  [[nodiscard]] bool native16() const { return native16_; }
  // The boundary's quads (a triangle is a quad with its last vertex twice), traced as
  // triangle pairs.
  [[nodiscard]] std::size_t quads() const { return quads_; }

 private:
  EmbreeDevice device_;
  RTCScene scene_ = nullptr;
  bool native16_ = false;
  std::size_t quads_ = 0;
};

}  // namespace fxt
