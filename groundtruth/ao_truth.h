// AO ground truth as a cached job: the cache key of each radius's image, and compute-or-load
// for the ray-traced truth and the height-field reference.
#pragma once

#include <optional>
#include <string>

#include "groundtruth/ao_integrator.h"
#include "groundtruth/gt_cache.h"

namespace fxt {

enum class AoReference { RayTraced, HeightField };

// Hashes the scene's content, the settings (every radius of the trace: adaptive stopping
// looks at all of them), the radius index, the reference kind and the GT code version.
std::string aoTruthKey(const Scene& scene, const AoSettings& settings, std::size_t radiusIndex,
                       AoReference reference);
// The same key from sceneContentHash(scene), for callers that make several: hashing a scene
// reads every vertex and texel (tens of ms for a textured one).
std::string aoTruthKeyOf(const std::string& sceneHash, const AoSettings& settings, std::size_t radiusIndex,
                         AoReference reference);

// Bumped whenever the height-field reference changes the numbers it produces (on top of
// kGroundTruthVersion). hf-2: Embree's non-robust traversal of its quads; hf-3: the quads as
// triangle pairs.
inline constexpr const char* kHeightFieldVersion = "hf-3";

struct AoTruth {
  AoResult result;
  bool fromCache = false;
};

// Loads every radius from `cache` if all are there; otherwise computes and stores them.
// `cache` may be null (compute only). `gbuffer`: renderGBuffer(rays), if the caller has it
// (the primary hits are then not traced again); null renders it.
AoTruth computeAoTruth(const RayScene& rays, const AoSettings& settings, AoReference reference,
                       const GroundTruthCache* cache, const Image* gbuffer = nullptr);

}  // namespace fxt
