#include "groundtruth/ao_settings.h"

#include "core/error.h"

namespace fxt {

const char* toString(AoWeighting weighting) {
  switch (weighting) {
    case AoWeighting::Cosine: return "cosine";
    case AoWeighting::Uniform: return "uniform";
    case AoWeighting::Obscurance: return "obscurance";
  }
  return "?";
}

const char* toString(AoSampler sampler) {
  return sampler == AoSampler::OwenSobol ? "owen-sobol" : "random";
}

AoWeighting parseAoWeighting(const std::string& name) {
  for (auto w : {AoWeighting::Cosine, AoWeighting::Uniform, AoWeighting::Obscurance}) {
    if (name == toString(w)) return w;
  }
  throw makeError("unknown AO weighting '{}' (cosine, uniform, obscurance)", name);
}

AoSampler parseAoSampler(const std::string& name) {
  for (auto s : {AoSampler::OwenSobol, AoSampler::Random}) {
    if (name == toString(s)) return s;
  }
  throw makeError("unknown sampler '{}' (owen-sobol, random)", name);
}

void AoSettings::validate() const {
  if (radii.empty()) throw makeError("AO radius: give at least one");
  for (double r : radii) {
    if (!(r > 0.0) || r > 1e6) throw makeError("AO radius {} is out of range (0, 1e6]", r);
  }
  if (replicates < 2 || replicates > 256) {
    throw makeError("AO replicates {} is out of range [2, 256]", replicates);
  }
  if (targetStderr > 0.0 && replicates < 4) {
    throw makeError("AO replicates {}: adaptive stopping (target stderr > 0) needs at least 4", replicates);
  }
  if (maxSamples > (1 << 24)) throw makeError("max samples {} is over 2^24", maxSamples);
  // A budget below minSamples caps the first round too (it is then the only one).
  if (minSamples < replicates || maxSamples < replicates) {
    throw makeError("min samples {} and max samples {} must be at least the replicates ({})", minSamples,
                    maxSamples, replicates);
  }
  if (!(targetStderr >= 0.0 && targetStderr < 1.0)) {
    throw makeError("target stderr {} is out of range [0, 1)", targetStderr);
  }
}

}  // namespace fxt
