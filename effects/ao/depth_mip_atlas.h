// Where each level of the depth pyramid lives. The runner's storage images have one mip level,
// so the pyramid is an atlas: level 0 (full resolution) at the origin, levels 1.. stacked in a
// column to its right. A texel of level m is the texel the mip chain would hold; only the
// addressing differs (AoTables.mipOrigin*).
#pragma once

#include <vector>

namespace fxt {

struct MipRect {
  int x = 0;  // atlas texel of the level's top-left corner
  int y = 0;
  int width = 1;   // max(1, full width >> m)
  int height = 1;  // max(1, full height >> m)
};

struct DepthMipAtlas {
  int width = 1;   // atlas size in texels
  int height = 1;
  std::vector<MipRect> levels;  // [0] is full resolution
};

// The levels a mip chain of a width x height image has: floor(log2(max(width, height))) + 1.
[[nodiscard]] int maxDepthMipLevels(int width, int height);

// The atlas of `levels` levels (1..maxDepthMipLevels) of a width x height image.
[[nodiscard]] DepthMipAtlas depthMipAtlas(int width, int height, int levels);

}  // namespace fxt
