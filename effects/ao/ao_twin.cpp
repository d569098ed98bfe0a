// Compiled with -ffp-contract=off (effects/CMakeLists.txt): the twin rounds after every
// operation, as the shaders' `precise` arithmetic does.
#include "effects/ao/ao_twin.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "effects/ao/ao_math.h"

namespace fxt {

namespace {

// Calls texel(x, y) for every texel of a width x height region, rows in parallel, writing into
// `out` at (x0 + x, y0 + y).
template <typename Texel, typename Fn>
void forEachTexel(TexelGrid<Texel>& out, int x0, int y0, int width, int height, Fn texel) {
  tbb::parallel_for(tbb::blocked_range<int>(0, height), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y < rows.end(); ++y) {
      for (int x = 0; x < width; ++x) out.at(x0 + x, y0 + y) = texel(x, y);
    }
  });
}

template <typename Texel, typename Fn>
TexelGrid<Texel> mapTexels(int width, int height, Fn texel) {
  TexelGrid<Texel> out(width, height);
  forEachTexel(out, 0, 0, width, height, texel);
  return out;
}

}  // namespace

template <typename T>
TexelGrid<T> AoEffectTwin<T>::cameraSpaceZPass(const TexelGrid<T>& storedDepth) const {
  const aomath::Constants<T> c(params_);
  FXT_CHECK(storedDepth.width == c.width && storedDepth.height == c.height);
  TexelGrid<T> atlas(params_.atlas.width, params_.atlas.height, T(0));
  forEachTexel(atlas, 0, 0, c.width, c.height,
               [&](int x, int y) { return aomath::cameraSpaceZ(storedDepth.at(x, y), c); });
  return atlas;
}

template <typename T>
auto AoEffectTwin<T>::normalPass(const TexelGrid<Vec4>& storedNormals, const TexelGrid<T>& atlas) const
    -> TexelGrid<Vec4> {
  using namespace aomath;
  using V3 = Vec3<T>;
  const Constants<T> c(params_);
  const auto& variant = params_.variant;
  if (variant.normalSource == NormalSource::GBuffer) {
    FXT_CHECK(storedNormals.width == c.width && storedNormals.height == c.height);
    return mapTexels<Vec4>(c.width, c.height, [&](int x, int y) {
      const Vec4 e = storedNormals.at(x, y);
      const V3 n = variant.normalEncoding == NormalEncoding::Oct8
                       ? octahedralDecode(glm::vec<2, T>(e.x, e.y))
                       : safeNormalize(V3(e.x, e.y, e.z));
      return Vec4(n, T(0));
    });
  }
  FXT_CHECK(atlas.width == params_.atlas.width && atlas.height == params_.atlas.height);
  const auto depthAt = [&](glm::ivec2 q) {
    if (q.x < 0 || q.y < 0 || q.x >= c.width || q.y >= c.height) return kSkyDepth<T>;
    return atlas.at(q.x, q.y);
  };
  // The shader's tangent(): towards the neighbor with the smaller depth jump (ties: + side).
  const auto tangent = [&](glm::ivec2 p, T z, V3 center, glm::ivec2 axis, V3& t) {
    const T zMinus = depthAt(p - axis);
    const T zPlus = depthAt(p + axis);
    const bool hasMinus = !isSky(zMinus);
    const bool hasPlus = !isSky(zPlus);
    const T jumpMinus = std::abs(z - zMinus);
    const T jumpPlus = std::abs(zPlus - z);
    if (hasPlus && (!hasMinus || jumpPlus <= jumpMinus)) {
      t = reconstructPosition(p + axis, zPlus, c) - center;
      return true;
    }
    if (hasMinus) {
      t = center - reconstructPosition(p - axis, zMinus, c);
      return true;
    }
    t = V3(0);
    return false;
  };
  return mapTexels<Vec4>(c.width, c.height, [&](int x, int y) {
    const glm::ivec2 p(x, y);
    const T z = atlas.at(x, y);
    V3 n(T(0), T(0), T(1));
    if (!isSky(z)) {
      const V3 center = reconstructPosition(p, z, c);
      V3 tx, ty;
      if (tangent(p, z, center, {1, 0}, tx) && tangent(p, z, center, {0, 1}, ty)) {
        const V3 away(tx.y * ty.z - tx.z * ty.y, tx.z * ty.x - tx.x * ty.z, tx.x * ty.y - tx.y * ty.x);
        n = safeNormalize(-away);
        const T facing = n.x * center.x + n.y * center.y + n.z * center.z;
        if (facing > T(0)) n = -n;
      }
    }
    return Vec4(n, T(0));
  });
}

template <typename T>
TexelGrid<T> AoEffectTwin<T>::depthMipPass(TexelGrid<T> atlas) const {
  FXT_CHECK(atlas.width == params_.atlas.width && atlas.height == params_.atlas.height);
  const auto& levels = params_.atlas.levels;
  for (std::size_t m = 1; m < levels.size(); ++m) {
    const MipRect& from = levels[m - 1];
    const MipRect& to = levels[m];
    forEachTexel(atlas, to.x, to.y, to.width, to.height, [&](int x, int y) {
      // SAO's rotated grid, clamped into a level whose side may be odd (or 1).
      const int sx = std::min(2 * x + ((y & 1) ^ 1), from.width - 1);
      const int sy = std::min(2 * y + ((x & 1) ^ 1), from.height - 1);
      return atlas.at(from.x + sx, from.y + sy);
    });
  }
  return atlas;
}

template <typename T>
auto AoEffectTwin<T>::gatherPass(const TexelGrid<T>& atlas, const TexelGrid<Vec4>& normals) const
    -> TexelGrid<Vec2> {
  using namespace aomath;
  using V3 = Vec3<T>;
  const Constants<T> c(params_);
  const auto& variant = params_.variant;
  const auto& kernel = params_.kernel;
  const auto& levels = params_.atlas.levels;
  FXT_CHECK(atlas.width == params_.atlas.width && atlas.height == params_.atlas.height);
  FXT_CHECK(normals.width == c.width && normals.height == c.height);
  const int positions = variant.mirrored ? variant.taps / 2 : variant.taps;
  FXT_CHECK_EQ(static_cast<std::size_t>(positions), kernel.tapAlpha.size());

  const auto tapObscurance = [&](glm::ivec2 q, int m, V3 center, V3 n, T zC) {
    const glm::ivec2 texel = glm::clamp(q, glm::ivec2(0), glm::ivec2(c.width - 1, c.height - 1));
    const MipRect& level = levels[static_cast<std::size_t>(m)];
    const glm::ivec2 mipTexel = glm::min(texel >> m, glm::ivec2(level.width - 1, level.height - 1));
    const T z = atlas.at(level.x + mipTexel.x, level.y + mipTexel.y);
    if (isSky(z)) return T(0);
    const V3 v = reconstructPosition(texel, z, c) - center;
    return falloff(v, n, zC, c);
  };

  return mapTexels<Vec2>(c.width, c.height, [&](int x, int y) {
    const glm::ivec2 p(x, y);
    const T zC = atlas.at(x, y);
    if (isSky(zC)) return Vec2(T(1), zC);
    const V3 center = reconstructPosition(p, zC, c);
    const V3 n(normals.at(x, y));
    const T diskRadius = std::min((c.projScale * c.radius) / zC, c.maxDiskRadius);
    const auto cell = static_cast<std::size_t>(FXT_AO_ROTATION_TILE * (y & (FXT_AO_ROTATION_TILE - 1)) +
                                               (x & (FXT_AO_ROTATION_TILE - 1)));
    const T rc = variant.rotate ? T(kernel.rotations[cell].x) : T(1);
    const T rs = variant.rotate ? T(kernel.rotations[cell].y) : T(0);
    T sum = T(0);
    for (int i = 0; i < positions; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const T tx = T(kernel.tapDirections[k].x);
      const T ty = T(kernel.tapDirections[k].y);
      const T dx = tx * rc - ty * rs;
      const T dy = tx * rs + ty * rc;
      const T ssR = T(kernel.tapAlpha[k]) * diskRadius;
      const glm::ivec2 d(static_cast<int>(std::floor(dx * ssR + T(0.5))),
                         static_cast<int>(std::floor(dy * ssR + T(0.5))));
      const int m = mipLevelFor(ssR, c);
      sum += tapObscurance(p + d, m, center, n, zC);
      if (variant.mirrored) sum += tapObscurance(p - d, m, center, n, zC);
    }
    return Vec2(std::clamp(T(1) - c.aoScale * sum, T(0), T(1)), zC);
  });
}

template <typename T>
auto AoEffectTwin<T>::blurPass(const TexelGrid<Vec2>& source, BlurAxis axis) const -> TexelGrid<Vec2> {
  using namespace aomath;
  const Constants<T> c(params_);
  const int radius = params_.variant.blurRadius;
  const auto& weights = params_.kernel.blurWeights;
  FXT_CHECK(source.width == c.width && source.height == c.height);
  FXT_CHECK_EQ(weights.size(), static_cast<std::size_t>(radius + 1));
  const bool horizontal = axis == BlurAxis::Horizontal;
  const glm::ivec2 step = horizontal ? glm::ivec2(1, 0) : glm::ivec2(0, 1);
  const int extent = horizontal ? c.width : c.height;
  return mapTexels<Vec2>(c.width, c.height, [&](int x, int y) {
    const Vec2 center = source.at(x, y);
    if (isSky(center.y)) return center;
    const int along = horizontal ? x : y;
    T weightSum = T(weights[0]);
    T sum = center.x * weightSum;
    for (int r = -radius; r <= radius; ++r) {
      if (r == 0 || along + r < 0 || along + r >= extent) continue;
      const Vec2 tap = source.at(x + step.x * r, y + step.y * r);
      if (isSky(tap.y)) continue;
      const T w = T(weights[static_cast<std::size_t>(std::abs(r))]) * depthWeight(tap.y, center.y, c);
      sum += tap.x * w;
      weightSum += w;
    }
    return Vec2(sum / weightSum, center.y);
  });
}

template <typename T>
AoTwinImages<T> AoEffectTwin<T>::run(const AoStoredInputs& stored) const {
  AoTwinImages<T> out;
  const TexelGrid<T> level0 = cameraSpaceZPass(convertAoGrid<T>(stored.depth));
  const TexelGrid<Vec4> storedNormals = convertAoGrid<Vec4>(stored.normals);
  out.normals = normalPass(storedNormals, level0);
  out.atlas = depthMipPass(level0);
  out.gathered = gatherPass(out.atlas, out.normals);
  const TexelGrid<Vec2>* last = &out.gathered;
  if (params_.variant.blurRadius > 0) {
    out.blurredX = blurPass(out.gathered, BlurAxis::Horizontal);
    out.blurred = blurPass(out.blurredX, BlurAxis::Vertical);
    last = &out.blurred;
  }
  out.visibility = TexelGrid<T>(last->width, last->height);
  for (std::size_t i = 0; i < last->texels.size(); ++i) out.visibility.texels[i] = last->texels[i].x;
  return out;
}

template class AoEffectTwin<float>;
template class AoEffectTwin<double>;

}  // namespace fxt
