// Compiled with -ffp-contract=off (effects/CMakeLists.txt): the twin rounds after every
// operation, as the shaders' `precise` arithmetic does.
#include "effects/motionblur/motion_blur_twin.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "effects/motionblur/motion_blur_math.h"

namespace fxt {

namespace {

// Calls texel(x, y) for every texel of a width x height grid, rows in parallel.
template <typename Texel, typename Fn>
TexelGrid<Texel> forEachTexel(int width, int height, Fn texel) {
  TexelGrid<Texel> out(width, height);
  tbb::parallel_for(tbb::blocked_range<int>(0, height), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y < rows.end(); ++y) {
      for (int x = 0; x < width; ++x) out.at(x, y) = texel(x, y);
    }
  });
  return out;
}

}  // namespace

template <typename T>
auto MotionBlurTwin<T>::velocityPass(const TexelGrid<Vec2>& velocity,
                                     const TexelGrid<T>& depth) const -> TexelGrid<Vec4> {
  using namespace mbmath;
  const auto& c = params_.constants;
  FXT_CHECK(velocity.width == c.width && velocity.height == c.height);
  FXT_CHECK(depth.width == c.width && depth.height == c.height);
  const T radius = T(c.maxRadius);
  return forEachTexel<Vec4>(c.width, c.height, [&](int x, int y) {
    const Vec2 v = clampToRadius(sanitizeVelocity(velocity.at(x, y)), radius);
    const Vec2 encoded = quantizeEncoded(encodeVelocity(v, radius), params_.variant.encoding);
    return Vec4(encoded, sanitizeDepth(depth.at(x, y)), T(0));
  });
}

template <typename T>
auto MotionBlurTwin<T>::tileMaxPass(const TexelGrid<Vec4>& packed) const -> TexelGrid<Vec2> {
  using namespace mbmath;
  const auto& c = params_.constants;
  FXT_CHECK(packed.width == c.width && packed.height == c.height);
  const T radius = T(c.maxRadius);
  return forEachTexel<Vec2>(c.tilesX, c.tilesY, [&](int tx, int ty) {
    const int x0 = tx * c.tileSize;
    const int y0 = ty * c.tileSize;
    const int x1 = std::min(x0 + c.tileSize, c.width);
    const int y1 = std::min(y0 + c.tileSize, c.height);
    Vec2 best(0);
    T bestSpeed2 = T(-1);
    for (int y = y0; y < y1; ++y) {
      for (int x = x0; x < x1; ++x) {
        const Vec4 p = packed.at(x, y);
        const Vec2 v = decodeVelocity(Vec2(p.x, p.y), radius);
        const T s2 = speedSquared(v);
        if (s2 > bestSpeed2) {
          best = v;
          bestSpeed2 = s2;
        }
      }
    }
    return best;
  });
}

template <typename T>
auto MotionBlurTwin<T>::neighborMaxPass(const TexelGrid<Vec2>& tileMax) const -> TexelGrid<Vec2> {
  using namespace mbmath;
  const auto& c = params_.constants;
  FXT_CHECK(tileMax.width == c.tilesX && tileMax.height == c.tilesY);
  return forEachTexel<Vec2>(c.tilesX, c.tilesY, [&](int tx, int ty) {
    Vec2 best(0);
    T bestSpeed2 = T(-1);
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = tx + dx;
        const int y = ty + dy;
        if (x < 0 || y < 0 || x >= c.tilesX || y >= c.tilesY) continue;
        const Vec2 v = tileMax.at(x, y);
        const T s2 = speedSquared(v);
        if (s2 > bestSpeed2) {
          best = v;
          bestSpeed2 = s2;
        }
      }
    }
    return best;
  });
}

template <typename T>
auto MotionBlurTwin<T>::reconstructionPass(const TexelGrid<Vec4>& color,
                                           const TexelGrid<Vec4>& packed,
                                           const TexelGrid<Vec2>& neighborMax) const
    -> TexelGrid<Vec4> {
  using namespace mbmath;
  using Vec3 = glm::vec<3, T>;
  const auto& c = params_.constants;
  const auto& variant = params_.variant;
  FXT_CHECK(color.width == c.width && color.height == c.height);
  FXT_CHECK(packed.width == c.width && packed.height == c.height);
  FXT_CHECK(neighborMax.width == c.tilesX && neighborMax.height == c.tilesY);
  const T radius = T(c.maxRadius);
  const T minSpeed = T(shader::kMbMinSpeed);
  const T stillSpeed = T(shader::kMbStillSpeed);
  const T extent = T(c.softDepthExtent);
  const auto rgb = [](const Vec4& v) { return Vec3(v.x, v.y, v.z); };

  return forEachTexel<Vec4>(c.width, c.height, [&](int px, int py) {
    const glm::ivec2 x(px, py);
    const Vec3 colorX = sanitizeColor(rgb(color.at(px, py)));
    const Vec2 vN = neighborMax.at(px / c.tileSize, py / c.tileSize);
    if (variant.branchOnVelocity && speedSquared(vN) <= stillSpeed * stillSpeed) {
      return Vec4(colorX, T(1));
    }

    const Vec4 packedX = packed.at(px, py);
    const Vec2 vC = decodeVelocity(Vec2(packedX.x, packedX.y), radius);
    const T zX = packedX.z;
    const T speedC = std::max(glm::length(vC), minSpeed);
    const bool centerMoves = speedSquared(vC) > minSpeed * minSpeed;

    T weight = T(c.centerWeight) / speedC;
    Vec3 sum = colorX * weight;
    const T j = jitter<T>(x, variant.jitter);
    const int middle = (variant.taps - 1) / 2;
    for (int i = 0; i < variant.taps; ++i) {
      if (i == middle) continue;
      const bool alongCenter =
          variant.alternateVelocities && centerMoves && ((std::abs(i - middle) & 1) == 0);
      const Vec2 v = alongCenter ? vC : vN;
      const glm::ivec2 y = tapTexel(x, v, tapPosition(i, j, variant.taps), c.width, c.height);
      const T d = glm::length(Vec2(y - x));

      const Vec4 packedY = packed.at(y.x, y.y);
      const T speedY =
          std::max(glm::length(decodeVelocity(Vec2(packedY.x, packedY.y), radius)), minSpeed);
      const T zY = packedY.z;
      const T inFront = softDepthCompare(zY, zX, extent);
      const T behind = softDepthCompare(zX, zY, extent);
      const T alpha =
          inFront * cone(d, speedY) + behind * cone(d, speedC) +
          T(shader::kMbMutuallyBlurryWeight) * cylinder(d, speedY) * cylinder(d, speedC);
      weight += alpha;
      sum += alpha * sanitizeColor(rgb(color.at(y.x, y.y)));
    }
    return Vec4(sum / weight, T(1));
  });
}

template <typename T>
MotionBlurTwinImages<T> MotionBlurTwin<T>::run(const MotionBlurInputs& inputs) const {
  MotionBlurTwinImages<T> out;
  out.packed = velocityPass(convertGrid<Vec2>(inputs.velocity), convertGrid<T>(inputs.depth));
  out.tileMax = tileMaxPass(out.packed);
  out.neighborMax = neighborMaxPass(out.tileMax);
  out.output = reconstructionPass(convertGrid<Vec4>(inputs.color), out.packed, out.neighborMax);
  return out;
}

template class MotionBlurTwin<float>;
template class MotionBlurTwin<double>;

}  // namespace fxt
