// Masks: which pixels a metric pools over (all valid pixels, depth-discontinuity edges, moving,
// static). Built from the G-buffer by the caller, who passes the channel names: metrics never
// includes the G-buffer's producers.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "core/image.h"

namespace fxt::metrics {

// A per-pixel yes/no over a width x height image, with the name its result rows carry.
class Mask {
 public:
  Mask() = default;
  Mask(std::string name, int width, int height, bool initial = false);

  [[nodiscard]] const std::string& name() const { return name_; }
  void rename(std::string name) { name_ = std::move(name); }
  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }
  [[nodiscard]] std::size_t pixelCount() const { return bits_.size(); }

  [[nodiscard]] bool operator[](std::size_t i) const { return bits_[i] != 0; }
  [[nodiscard]] bool at(int x, int y) const { return bits_[index(x, y)] != 0; }
  void set(std::size_t i, bool value) { bits_[i] = value ? 1 : 0; }
  void set(int x, int y, bool value) { set(index(x, y), value); }

  // Pixels inside the mask.
  [[nodiscard]] std::size_t count() const;
  [[nodiscard]] bool sameSize(const Mask& other) const {
    return width_ == other.width_ && height_ == other.height_;
  }

 private:
  [[nodiscard]] std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(x);
  }

  std::string name_;
  int width_ = 0;
  int height_ = 0;
  std::vector<std::uint8_t> bits_;
};

// Set algebra; sizes must match (fxt::Error names both masks otherwise).
Mask intersect(const Mask& a, const Mask& b, std::string name);
Mask subtract(const Mask& a, const Mask& b, std::string name);  // in a and not in b
// Every pixel within `radius` pixels (Chebyshev: a (2r+1)^2 square) of a pixel of `mask`.
Mask dilate(const Mask& mask, int radius);

// Where the G-buffer says "sky": depth +inf. Sky pixels have no surface, so no AO to compare.
struct SkyFromDepth {
  const Image* gbuffer = nullptr;  // holds the depth plane; same size as the reference
  std::string depthChannel;        // linear depth, > 0 on surfaces, +inf on sky ("gbuffer.Z")
};

// "valid": pixels where every listed channel of `reference` is finite and, when `sky` is given,
// the depth is finite (not sky). The ground truth's own no-data marker is NaN (ao.V on sky).
Mask validMask(const Image& reference, const std::vector<std::string>& channels,
               const std::optional<SkyFromDepth>& sky = std::nullopt);

enum class Neighborhood { kFour, kEight };

struct EdgeMaskSettings {
  // A pixel is on an edge when its depth z and a neighbor's depth z' differ by more than this
  // fraction of the nearer one: |z - z'| / min(z, z') > threshold. Relative, so the same
  // silhouette counts at 1 m and at 100 m. (0, inf); 0.1 = a 10% jump. A floor seen at a
  // grazing angle changes faster than this per pixel only where it is nearly edge-on.
  double relativeDepthJump = 0.1;
  Neighborhood neighborhood = Neighborhood::kEight;
  int dilationRadius = 0;  // pixels, [0, 64]: grows the edge band (screen-space filters reach over)
};

// "edges": surface pixels (finite depth) next to a depth discontinuity, on both sides of it;
// a surface pixel next to sky is an edge (a silhouette), a sky pixel never is. Dilation grows
// the band but keeps it on surface pixels. Throws fxt::Error for a NaN or non-positive depth
// (naming the pixel) or out-of-range settings.
Mask edgeMask(const Image& gbuffer, const std::string& depthChannel,
              const EdgeMaskSettings& settings = {});

struct MovingMaskSettings {
  // |v| above this, in the velocity channels' unit (pixels in the G-buffer: half the screen
  // displacement over the exposure), [0, inf). 0.5 px: below it the blur stays under a pixel.
  double minSpeed = 0.5;
};

// "moving": pixels with |(vx, vy)| > minSpeed. Throws fxt::Error naming the channel and pixel
// of a non-finite velocity (the G-buffer writes 0 on sky, never NaN).
Mask movingMask(const Image& gbuffer, const std::array<std::string, 2>& velocityChannels,
                const MovingMaskSettings& settings = {});

// "static": valid and not moving.
Mask staticMask(const Mask& valid, const Mask& moving);

}  // namespace fxt::metrics
