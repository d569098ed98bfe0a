// A readback of a finished submission as a typed texel grid (what every effect hands back to
// its caller and its parity tests).
#pragma once

#include <cstring>

#include "core/error.h"
#include "effects/texel_grid.h"
#include "effects/vulkan/command_recorder.h"

namespace fxt::vk {

template <typename Texel>
TexelGrid<Texel> readGrid(const CommandRecorder& commands, Readback readback, int width, int height) {
  TexelGrid<Texel> grid(width, height);
  const auto bytes = commands.read(readback);
  FXT_CHECK_EQ(bytes.size(), grid.texels.size() * sizeof(Texel));
  std::memcpy(grid.texels.data(), bytes.data(), bytes.size());
  return grid;
}

}  // namespace fxt::vk
