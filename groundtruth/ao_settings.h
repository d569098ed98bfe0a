// Settings of the ambient-occlusion ground truth: what is integrated (the weighting), how
// (the sampler and its budget), and for which radii. Plain data with defaults; validate()
// turns bad values into errors that name the option.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace fxt {

enum class AoWeighting {
  Cosine,      // V_r = (1/pi) Int [no hit within r] cos(theta) dw: true hemisphere AO
  Uniform,     // V_r = (1/2pi) Int [no hit within r] dw
  Obscurance,  // V_r = 1 - (1/pi) Int max(1 - d(w)/r, 0) cos(theta) dw: the seed's falloff
};

enum class AoSampler {
  OwenSobol,  // Owen-scrambled Sobol points, one independent scramble per replicate
  Random,     // independent uniform points: the baseline
};

const char* toString(AoWeighting weighting);
const char* toString(AoSampler sampler);
AoWeighting parseAoWeighting(const std::string& name);  // throws fxt::Error
AoSampler parseAoSampler(const std::string& name);

struct AoSettings {
  std::vector<double> radii{0.5};  // world units, each in (0, 1e6]; one trace serves all
  AoWeighting weighting = AoWeighting::Cosine;
  AoSampler sampler = AoSampler::OwenSobol;
  // Independent scrambles per pixel, [2, 256] ([4, 256] with a target: the stopping rule
  // splits them in two halves): the standard error's source.
  int replicates = 16;
  // Per pixel, >= replicates: the first round, before the first stopping check (capped by
  // maxSamples). 512 (32 per replicate): with fewer, replicates pinned by stratification stop
  // pixels early and bias V by up to 15% of a 0.01 target (docs/ground-truth-statistics.md).
  int minSamples = 64;
  int maxSamples = 4096;        // per pixel, [replicates, 2^24]
  double targetStderr = 0.005;  // per-pixel standard error of V to stop at, [0, 1); 0: run to max
  std::uint32_t seed = 0;

  void validate() const;
};

}  // namespace fxt
