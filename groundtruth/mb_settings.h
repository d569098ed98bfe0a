// Settings of the motion-blur ground truth: which shutter is integrated (the scene's, or an
// exposure override), with which time sampler and budget. Plain data with defaults; validate()
// turns bad values into errors that name the option.
#pragma once

#include <cstdint>
#include <optional>

#include "groundtruth/ao_settings.h"
#include "scenes/scene.h"

namespace fxt {

struct MbSettings {
  // Frames, [0, 1]; unset: the scene's own exposure. The shutter center never changes (the
  // sharp frame is the scene's pose at its center), only its length.
  std::optional<double> exposure;
  // The time sampler: Owen-scrambled Sobol dimension 0 (stratified in time, one independent
  // scramble per replicate) or independent uniform times. Shared with AO: the same sequences.
  AoSampler sampler = AoSampler::OwenSobol;
  // Independent scrambles per pixel, [2, 256] ([4, 256] with a target: the stopping rule
  // splits them in two halves): the standard error's source.
  int replicates = 16;
  int minSamples = 64;          // shutter times per pixel, >= replicates: the first round (capped by maxSamples)
  int maxSamples = 4096;        // shutter times per pixel, [replicates, 2^24]
  double targetStderr = 0.005;  // per-pixel standard error (max over R, G, B) to stop at, [0, 1); 0: run to max
  std::uint32_t seed = 0;

  void validate() const;
};

// The scene with the settings' exposure applied. Call it before building the RayScene: the
// motion time steps, the G-buffer's velocity and the cache key all depend on the shutter.
Scene withMbShutter(Scene scene, const MbSettings& settings);

}  // namespace fxt
