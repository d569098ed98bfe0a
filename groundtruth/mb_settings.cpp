#include "groundtruth/mb_settings.h"

#include <cmath>

#include "core/error.h"

namespace fxt {

void MbSettings::validate() const {
  if (exposure && !(*exposure >= 0.0 && *exposure <= 1.0)) {
    throw makeError("motion-blur exposure {} is out of range [0, 1] frames", *exposure);
  }
  if (replicates < 2 || replicates > 256) {
    throw makeError("motion-blur replicates {} is out of range [2, 256]", replicates);
  }
  if (targetStderr > 0.0 && replicates < 4) {
    throw makeError("motion-blur replicates {}: adaptive stopping (target stderr > 0) needs at least 4", replicates);
  }
  if (maxSamples > (1 << 24)) throw makeError("motion-blur max samples {} is over 2^24", maxSamples);
  // A budget below minSamples caps the first round too (it is then the only one).
  if (minSamples < replicates || maxSamples < replicates) {
    throw makeError("motion-blur min samples {} and max samples {} must be at least the replicates ({})",
                    minSamples, maxSamples, replicates);
  }
  if (!(targetStderr >= 0.0 && targetStderr < 1.0)) {
    throw makeError("motion-blur target stderr {} is out of range [0, 1)", targetStderr);
  }
}

Scene withMbShutter(Scene scene, const MbSettings& settings) {
  settings.validate();
  if (settings.exposure) scene.shutter.exposure = *settings.exposure;
  return scene;
}

}  // namespace fxt
