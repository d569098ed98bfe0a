#include "scenes/node_origin.h"

#include "core/error.h"

namespace fxt {

NodeOrigin::NodeOrigin(const Scene& scene, int node) {
  FXT_CHECK(node >= 0 && static_cast<std::size_t>(node) < scene.nodes.size());
  for (int n = node; n >= 0; n = scene.nodes[static_cast<std::size_t>(n)].parent) {
    const TransformTrack& track = scene.nodes[static_cast<std::size_t>(n)].track;
    const bool fixed = track.linearPartConstant();
    levels_.push_back({&track, fixed, fixed ? track.evaluate(track.referenceTime).matrix() : dmat4(1.0)});
  }
}

dvec3 NodeOrigin::at(double t) const {
  // Column 3 of each product in Scene::worldTransform, term by term in glm's order (column j
  // of A * B is A[0] B[j][0] + A[1] B[j][1] + A[2] B[j][2] + A[3] B[j][3], left to right), so
  // the bits are those of worldTransform(node, t)[3]. A fixed level's matrix differs from
  // evaluate(t).matrix() only in its translation, which is evaluated as evaluate() does.
  dvec4 p(0.0, 0.0, 0.0, 1.0);
  for (const Level& level : levels_) {
    dmat4 m;
    if (level.linearFixed) {
      m = level.matrix;
      m[3] = dvec4(level.track->translationAt(t), 1.0);
    } else {
      m = level.track->evaluate(t).matrix();
    }
    p = m[0] * p[0] + m[1] * p[1] + m[2] * p[2] + m[3] * p[3];
  }
  return dvec3(p);
}

}  // namespace fxt
