// A width x height grid of texels, row-major with row 0 at the top: the host-side copy of one
// GPU image, and what the C++ twins of the passes read and write.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "core/error.h"

namespace fxt {

template <typename Texel>
struct TexelGrid {
  int width = 0;
  int height = 0;
  std::vector<Texel> texels;

  TexelGrid() = default;
  TexelGrid(int w, int h, Texel fill = Texel(0))
      : width(w),
        height(h),
        texels(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), fill) {
    FXT_CHECK_MSG(w > 0 && h > 0, "TexelGrid {}x{}", w, h);
  }

  [[nodiscard]] std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
           static_cast<std::size_t>(x);
  }
  [[nodiscard]] Texel& at(int x, int y) { return texels[index(x, y)]; }
  [[nodiscard]] const Texel& at(int x, int y) const { return texels[index(x, y)]; }

  [[nodiscard]] std::span<const std::byte> bytes() const {
    return std::as_bytes(std::span(texels));
  }
};

}  // namespace fxt
