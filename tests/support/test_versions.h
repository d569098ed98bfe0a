// Versions for tests that plan sweeps: fixed strings, so that row keys are the same in every
// run of a test (key_coverage_test.cpp sets every field itself, for its own purpose).
#pragma once

#include "pipeline/versions.h"

namespace fxt::testing {

inline Versions someVersions() {
  Versions v;
  v.fxtruth = "test";
  v.device = "a device";
  v.shadersHash = "0123";
  return v;
}

}  // namespace fxt::testing
