#include "effects/ao/depth_mip_atlas.h"

#include <algorithm>
#include <bit>

#include "core/error.h"

namespace fxt {

int maxDepthMipLevels(int width, int height) {
  FXT_CHECK(width > 0 && height > 0);
  return std::bit_width(static_cast<unsigned>(std::max(width, height)));
}

DepthMipAtlas depthMipAtlas(int width, int height, int levels) {
  FXT_CHECK_MSG(levels >= 1 && levels <= maxDepthMipLevels(width, height), "{} levels for {}x{}",
                levels, width, height);
  DepthMipAtlas atlas;
  atlas.levels.push_back({0, 0, width, height});
  int y = 0;
  for (int m = 1; m < levels; ++m) {
    const MipRect level{width, y, std::max(1, width >> m), std::max(1, height >> m)};
    atlas.levels.push_back(level);
    y += level.height;
  }
  atlas.width = width + (levels > 1 ? atlas.levels[1].width : 0);
  atlas.height = std::max(height, y);
  return atlas;
}

}  // namespace fxt
