#include "metrics/mask.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.h"
#include "core/math.h"

namespace fxt::metrics {

namespace {

constexpr int kMaxDilation = 64;

void requireSameSize(const Mask& a, const Mask& b) {
  if (!a.sameSize(b)) {
    throw makeError("mask '{}' is {}x{} but mask '{}' is {}x{}", a.name(), a.width(), a.height(),
                    b.name(), b.width(), b.height());
  }
}

// The depth plane as a surface test: finite and positive is a surface, +inf is sky, anything
// else is a broken G-buffer.
std::span<const float> checkedDepth(const Image& gbuffer, const std::string& channel) {
  const auto depth = gbuffer.channel(channel);
  const auto w = static_cast<std::size_t>(gbuffer.width());
  for (std::size_t i = 0; i < depth.size(); ++i) {
    const float z = depth[i];
    if (std::isnan(z) || z <= 0.0f) {  // -inf is caught by <= 0
      throw makeError(
          "depth channel '{}' is {} at pixel ({}, {}): linear depth must be > 0, or "
          "+inf on sky",
          channel, z, i % w, i / w);
    }
  }
  return depth;
}

}  // namespace

Mask::Mask(std::string name, int width, int height, bool initial)
    : name_(std::move(name)), width_(width), height_(height) {
  if (width <= 0 || height <= 0) {
    throw makeError("mask '{}': size {}x{} must be positive", name_, width, height);
  }
  bits_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), initial ? 1 : 0);
}

std::size_t Mask::count() const {
  return static_cast<std::size_t>(std::count(bits_.begin(), bits_.end(), std::uint8_t{1}));
}

Mask intersect(const Mask& a, const Mask& b, std::string name) {
  requireSameSize(a, b);
  Mask out(std::move(name), a.width(), a.height());
  for (std::size_t i = 0; i < a.pixelCount(); ++i) out.set(i, a[i] && b[i]);
  return out;
}

Mask subtract(const Mask& a, const Mask& b, std::string name) {
  requireSameSize(a, b);
  Mask out(std::move(name), a.width(), a.height());
  for (std::size_t i = 0; i < a.pixelCount(); ++i) out.set(i, a[i] && !b[i]);
  return out;
}

Mask dilate(const Mask& mask, int radius) {
  if (radius < 0 || radius > kMaxDilation) {
    throw makeError("mask '{}': dilation radius {} is outside [0, {}]", mask.name(), radius,
                    kMaxDilation);
  }
  if (radius == 0) return mask;
  // A square is separable: dilate the rows, then the columns of the result.
  const int w = mask.width(), h = mask.height();
  Mask rows(mask.name(), w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      bool any = false;
      for (int dx = std::max(0, x - radius); dx <= std::min(w - 1, x + radius) && !any; ++dx) {
        any = mask.at(dx, y);
      }
      rows.set(x, y, any);
    }
  }
  Mask out(mask.name(), w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      bool any = false;
      for (int dy = std::max(0, y - radius); dy <= std::min(h - 1, y + radius) && !any; ++dy) {
        any = rows.at(x, dy);
      }
      out.set(x, y, any);
    }
  }
  return out;
}

Mask validMask(const Image& reference, const std::vector<std::string>& channels,
               const std::optional<SkyFromDepth>& sky) {
  if (channels.empty()) throw makeError("validMask: no reference channels named");
  Mask out("valid", reference.width(), reference.height(), true);
  for (const auto& name : channels) {
    const auto plane = reference.channel(name);
    for (std::size_t i = 0; i < plane.size(); ++i) {
      if (!std::isfinite(plane[i])) out.set(i, false);
    }
  }
  if (sky) {
    if (sky->gbuffer == nullptr) throw makeError("validMask: sky test has no G-buffer image");
    const Image& g = *sky->gbuffer;
    if (g.width() != reference.width() || g.height() != reference.height()) {
      throw makeError("validMask: G-buffer is {}x{} but the reference is {}x{}", g.width(),
                      g.height(), reference.width(), reference.height());
    }
    const auto depth = checkedDepth(g, sky->depthChannel);
    for (std::size_t i = 0; i < depth.size(); ++i) {
      if (!std::isfinite(depth[i])) out.set(i, false);
    }
  }
  return out;
}

Mask edgeMask(const Image& gbuffer, const std::string& depthChannel,
              const EdgeMaskSettings& settings) {
  if (!(settings.relativeDepthJump > 0.0) || !std::isfinite(settings.relativeDepthJump)) {
    throw makeError("edge mask: relativeDepthJump {} must be in (0, inf)",
                    settings.relativeDepthJump);
  }
  const auto depth = checkedDepth(gbuffer, depthChannel);
  const int w = gbuffer.width(), h = gbuffer.height();
  const double threshold = settings.relativeDepthJump;
  auto z = [&](int x, int y) { return static_cast<double>(depth[gbuffer.index(x, y)]); };
  // Symmetric in the two pixels, so both sides of a step are marked. A sky neighbor
  // (z' = +inf) is an infinite jump.
  auto jumps = [&](double a, double b) {
    if (std::isinf(b)) return true;
    return std::abs(a - b) > threshold * std::min(a, b);
  };
  static constexpr std::array<ivec2, 8> kOffsets{ivec2{1, 0},  ivec2{-1, 0}, ivec2{0, 1},
                                                 ivec2{0, -1}, ivec2{1, 1},  ivec2{-1, 1},
                                                 ivec2{1, -1}, ivec2{-1, -1}};
  const std::size_t neighbors = settings.neighborhood == Neighborhood::kFour ? 4 : 8;

  Mask surface("surface", w, h);
  Mask edges("edges", w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double zc = z(x, y);
      if (std::isinf(zc)) continue;  // sky: never an edge pixel
      surface.set(x, y, true);
      bool edge = false;
      for (std::size_t k = 0; k < neighbors && !edge; ++k) {
        const int nx = x + kOffsets[k].x, ny = y + kOffsets[k].y;
        if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;  // the image border is no edge
        edge = jumps(zc, z(nx, ny));
      }
      edges.set(x, y, edge);
    }
  }
  if (settings.dilationRadius != 0) {
    edges = intersect(dilate(edges, settings.dilationRadius), surface, "edges");
  }
  return edges;
}

Mask movingMask(const Image& gbuffer, const std::array<std::string, 2>& velocityChannels,
                const MovingMaskSettings& settings) {
  if (!(settings.minSpeed >= 0.0) || !std::isfinite(settings.minSpeed)) {
    throw makeError("moving mask: minSpeed {} must be in [0, inf)", settings.minSpeed);
  }
  const auto vx = gbuffer.channel(velocityChannels[0]);
  const auto vy = gbuffer.channel(velocityChannels[1]);
  const auto w = static_cast<std::size_t>(gbuffer.width());
  Mask out("moving", gbuffer.width(), gbuffer.height());
  for (std::size_t i = 0; i < vx.size(); ++i) {
    for (int c = 0; c < 2; ++c) {
      const float v = c == 0 ? vx[i] : vy[i];
      if (!std::isfinite(v)) {
        throw makeError("velocity channel '{}' is {} at pixel ({}, {})",
                        velocityChannels[static_cast<std::size_t>(c)], v, i % w, i / w);
      }
    }
    out.set(i,
            std::hypot(static_cast<double>(vx[i]), static_cast<double>(vy[i])) > settings.minSpeed);
  }
  return out;
}

Mask staticMask(const Mask& valid, const Mask& moving) { return subtract(valid, moving, "static"); }

}  // namespace fxt::metrics
