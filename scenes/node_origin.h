// A node's world position over frame time, with what cannot move along its chain made once:
// the bits of Scene::worldTransform(node, t)[3], a matrix-vector product a level instead of a
// matrix product. The motion-blur truth's translating camera asks for it at every sample,
// where building every level's whole matrix (quaternion to matrix, rotation and scale keys)
// took 6-10% of its time on boombox (perf, bench/README.md).
#pragma once

#include <vector>

#include "scenes/scene.h"

namespace fxt {

class NodeOrigin {
 public:
  // Holds on to the tracks of `node`'s chain: the scene outlives it, its nodes unchanged.
  NodeOrigin(const Scene& scene, int node);

  [[nodiscard]] dvec3 at(double t) const;

 private:
  struct Level {
    const TransformTrack* track;
    bool linearFixed;  // TransformTrack::linearPartConstant: columns 0-2 of `matrix` hold
    dmat4 matrix;
  };
  std::vector<Level> levels_;  // the node first, its root last
};

}  // namespace fxt
