#include "scenes/scene.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace fxt {

namespace {
float wrapUnit(float x) { return x - std::floor(x); }
}  // namespace

vec4 Texture::sample(vec2 uv) const {
  FXT_CHECK(width > 0 && height > 0);
  // Texel centers sit at (i + 0.5) / width.
  const float fx = wrapUnit(uv.x) * static_cast<float>(width) - 0.5f;
  const float fy = wrapUnit(uv.y) * static_cast<float>(height) - 0.5f;
  const float x0f = std::floor(fx);
  const float y0f = std::floor(fy);
  const float ax = fx - x0f;
  const float ay = fy - y0f;
  auto wrap = [](int i, int n) { return ((i % n) + n) % n; };
  const int x0 = wrap(static_cast<int>(x0f), width);
  const int y0 = wrap(static_cast<int>(y0f), height);
  const int x1 = wrap(x0 + 1, width);
  const int y1 = wrap(y0 + 1, height);
  auto texel = [&](int x, int y) {
    return texels[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                  static_cast<std::size_t>(x)];
  };
  return (texel(x0, y0) * (1 - ax) + texel(x1, y0) * ax) * (1 - ay) +
         (texel(x0, y1) * (1 - ax) + texel(x1, y1) * ax) * ay;
}

const char* effectName(Effect effect) {
  switch (effect) {
    case Effect::AmbientOcclusion:
      return "ao";
    case Effect::MotionBlur:
      return "motion_blur";
  }
  return "?";
}

int Scene::addNode(Node node) {
  FXT_CHECK(node.parent < static_cast<int>(nodes.size()));
  nodes.push_back(std::move(node));
  return static_cast<int>(nodes.size()) - 1;
}

dmat4 Scene::worldTransform(int node, double t) const {
  dmat4 m(1.0);
  // Parents always precede children (addNode enforces it), so this walk ends.
  for (int n = node; n >= 0; n = nodes[static_cast<std::size_t>(n)].parent) {
    m = nodes[static_cast<std::size_t>(n)].track.evaluate(t).matrix() * m;
  }
  return m;
}

bool Scene::nodeOnlyTranslatesWithin(int node, double t0, double t1) const {
  // The linear part of a product of affine matrices is the product of their linear parts.
  for (int n = node; n >= 0; n = nodes[static_cast<std::size_t>(n)].parent) {
    if (!nodes[static_cast<std::size_t>(n)].track.orientationStaticWithin(t0, t1)) return false;
  }
  return true;
}

bool Scene::nodeStaticWithin(int node, double t0, double t1) const {
  for (int n = node; n >= 0; n = nodes[static_cast<std::size_t>(n)].parent) {
    if (!nodes[static_cast<std::size_t>(n)].track.isStaticWithin(t0, t1)) return false;
  }
  return true;
}

bool Scene::hasMotion() const {
  const double t0 = shutter.open();
  const double t1 = shutter.close();
  if (!(t1 > t0)) return false;
  if (camera.node >= 0 && !nodeStaticWithin(camera.node, t0, t1)) return true;
  return std::any_of(instances.begin(), instances.end(),
                     [&](const Instance& i) { return !nodeStaticWithin(i.node, t0, t1); });
}

std::size_t Scene::triangleCount() const {
  std::size_t n = 0;
  for (const auto& i : instances) n += meshes[static_cast<std::size_t>(i.mesh)].triangles.size();
  return n;
}

}  // namespace fxt
