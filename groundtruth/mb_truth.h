// Motion-blur ground truth as a cached job: the cache key, and compute-or-load of the
// shutter-integrated color together with the sharp frame (color, depth, velocity) of the same
// shutter, so a shader is handed a consistent set.
#pragma once

#include <string>

#include "groundtruth/gbuffer.h"
#include "groundtruth/gt_cache.h"
#include "groundtruth/mb_integrator.h"

namespace fxt {

// Bumped whenever the motion-blur integrator changes the numbers it produces (on top of
// kGroundTruthVersion, which covers the shared tracing and shading).
inline constexpr const char* kMbTruthVersion = "mb-2";

// Hashes the scene's content (shutter included: apply the exposure first, withMbShutter), the
// sampler and its budget, the seed and the code versions.
std::string mbTruthKey(const Scene& scene, const MbSettings& settings);
// The same from sceneContentHash(scene) (hashing a scene reads all of its vertices and texels).
std::string mbTruthKeyOf(const std::string& sceneHash, const MbSettings& settings);

// True when nothing visible and not the camera moves while the shutter is open (or the
// exposure is 0): the ground truth is then the sharp frame, exactly, and a plan may skip it.
bool mbTruthIsSharpFrame(const Scene& scene);

struct MbTruth {
  Image blurred;        // mb.* channels (mb_integrator.h)
  Image sharp;          // the G-buffer at the shutter center, velocity over the same shutter
  MbStats stats;        // of the integration: zero rays when loaded or when it is the sharp frame
  GBufferStats sharpStats;
  bool fromCache = false;
  bool sharpFrame = false;  // mbTruthIsSharpFrame: blurred = sharp color, stderr 0, 1 sample
};

// The sharp frame is always rendered (one ray per pixel); the integration is loaded from
// `cache` when there, else computed and stored. A scene without motion is never integrated or
// cached. `cache` may be null (compute only).
MbTruth computeMbTruth(const RayScene& rays, const MbSettings& settings, const GroundTruthCache* cache);

}  // namespace fxt
