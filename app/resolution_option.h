// `--resolution WIDTH HEIGHT`, shared by every verb that renders: one check, one message.
#pragma once

#include <optional>
#include <vector>

#include "core/error.h"
#include "core/math.h"

namespace fxt::app {

// Empty (the option was not given): nullopt. Throws fxt::Error unless two sides in 1..16384.
inline std::optional<ivec2> resolutionFrom(const std::vector<int>& values) {
  if (values.empty()) return std::nullopt;
  if (values.size() != 2 || values[0] < 1 || values[1] < 1 || values[0] > 16384 || values[1] > 16384) {
    throw makeError("--resolution: expected WIDTH HEIGHT, each 1..16384");
  }
  return ivec2(values[0], values[1]);
}

}  // namespace fxt::app
