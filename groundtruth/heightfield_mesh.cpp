#include "groundtruth/heightfield_mesh.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/error.h"
#include "groundtruth/ao_integrator.h"
#include "groundtruth/gbuffer.h"

namespace fxt {

namespace {

// Corners of a pixel, counter-clockwise on the image: (x, y), (x+1, y), (x+1, y+1), (x, y+1).
constexpr int kCornerX[4] = {0, 1, 1, 0};
constexpr int kCornerY[4] = {0, 0, 1, 1};

}  // namespace

HeightFieldMesh::HeightFieldMesh(const Image& gbuffer, const PinholeCamera& camera, double reach) {
  const int width = gbuffer.width(), height = gbuffer.height();
  const auto depth = gbuffer.channel(gbuffer::kDepth);
  std::span<const float> position[3], normal[3];
  for (int c = 0; c < 3; ++c) {
    position[c] = gbuffer.channel(gbuffer::kPosition[c]);
    normal[c] = gbuffer.channel(gbuffer::kNormal[c]);
  }
  // Rays start at visible points and go at most `reach`: no ray gets deeper than this. Planes
  // are cut off there (the space behind them beyond it is never asked about).
  double deepest = 0.0;
  for (float d : depth) {
    if (std::isfinite(d)) deepest = std::max(deepest, double(d));
  }
  const double far = 2.0 * (deepest + reach) + 1.0;

  // The rays through the pixel corners, scaled to unit depth: a point of depth D on corner
  // ray c is eye + D w_c.
  const dvec3 eye = camera.position(), forward = camera.forward();
  std::vector<dvec3> cornerRays(static_cast<std::size_t>(width + 1) * static_cast<std::size_t>(height + 1));
  for (int y = 0; y <= height; ++y) {
    for (int x = 0; x <= width; ++x) {
      const dvec3 d = camera.ray(x, y).direction;
      cornerRays[static_cast<std::size_t>(y) * static_cast<std::size_t>(width + 1) + static_cast<std::size_t>(x)] =
          d / glm::dot(d, forward);
    }
  }
  auto cornerRay = [&](int x, int y) -> const dvec3& {
    return cornerRays[static_cast<std::size_t>(y) * static_cast<std::size_t>(width + 1) + static_cast<std::size_t>(x)];
  };

  // Each pixel's plane n.(p - q) = -offset on its four corner rays: depth (h - offset) / g,
  // h = n.(q - eye), g = n.w. Where g >= 0 the ray never goes behind the plane; there, and
  // past `far`, the corner is at `far`. Sky: every corner at `far` (nothing there).
  const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  std::vector<float> cornerDepth(4 * pixels);
  std::vector<float> vertices(4 * pixels * 3);
  std::vector<bool> sky(pixels), clamped(pixels);
  struct PlaneOf {
    dvec3 n;
    double h, offset;
  };
  std::vector<PlaneOf> plane(pixels);
  auto planeDepth = [&](const PlaneOf& p, const dvec3& w) {
    const double g = glm::dot(p.n, w);
    return g < 0.0 ? (p.h - p.offset) / g : std::numeric_limits<double>::infinity();
  };
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const std::size_t k = static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x);
      sky[k] = !std::isfinite(depth[k]);
      const dvec3 q(position[0][k], position[1][k], position[2][k]);
      const dvec3 n(normal[0][k], normal[1][k], normal[2][k]);
      const double h = glm::dot(n, q - eye), offset = AmbientOcclusionIntegrator::rayOffset(q);
      plane[k] = {n, h, offset};
      for (int c = 0; c < 4; ++c) {
        const dvec3& w = cornerRay(x + kCornerX[c], y + kCornerY[c]);
        double D = far;
        if (!sky[k]) {
          const double exact = planeDepth(plane[k], w);
          D = std::clamp(exact, 1e-9 * far, far);
          if (D != exact) clamped[k] = true;
        }
        cornerDepth[4 * k + static_cast<std::size_t>(c)] = static_cast<float>(D);
        const vec3 v(eye + D * w);
        std::copy(&v.x, &v.x + 3, &vertices[(4 * k + static_cast<std::size_t>(c)) * 3]);
      }
    }
  }

  std::vector<unsigned> triangles;
  triangles.reserve(pixels * 3 * 6);
  auto vertex = [](std::size_t k, int c) { return static_cast<unsigned>(4 * k + static_cast<std::size_t>(c)); };
  auto add = [&](unsigned a, unsigned b, unsigned c) { triangles.insert(triangles.end(), {a, b, c}); };
  // The wall on a side plane between edge (a1, a2) of one pixel and (b1, b2) of the other,
  // corners on the same two corner rays: the region between the two lines. Lines that cross
  // make two triangles meeting at the crossing (a new vertex); lines that coincide (a plane
  // running on across the edge: only the offsets differ, by far under a micron) make none.
  auto wall = [&](unsigned a1, unsigned a2, unsigned b1, unsigned b2) {
    const double d1 = double(cornerDepth[a1]) - cornerDepth[b1], d2 = double(cornerDepth[a2]) - cornerDepth[b2];
    const double scale = 1e-7 * std::max({double(cornerDepth[a1]), double(cornerDepth[a2]), 1e-30});
    if (std::abs(d1) <= scale && std::abs(d2) <= scale) return;
    if (d1 * d2 >= 0.0) {
      add(a1, a2, b2);
      add(a1, b2, b1);
      return;
    }
    const double t = d1 / (d1 - d2);
    const auto x = static_cast<unsigned>(vertices.size() / 3);
    for (int i = 0; i < 3; ++i) {
      vertices.push_back(static_cast<float>((1.0 - t) * vertices[a1 * 3 + static_cast<unsigned>(i)] +
                                            t * vertices[a2 * 3 + static_cast<unsigned>(i)]));
    }
    add(a1, x, b1);
    add(x, a2, b2);
  };
  // Patches: pixels on one plane (their corners within 1e-7 of its depths, the tolerance the
  // walls between them are dropped at) share one quad over the rectangle they fill, found
  // greedily (a run along the row, then the rows below it while the whole run matches).
  // Planar scenes need a handful of quads instead of two triangles a pixel.
  auto index = [&](int x, int y) { return static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x); };
  auto onPlane = [&](const PlaneOf& p, int x, int y) {
    const std::size_t k = index(x, y);
    if (sky[k] || clamped[k]) return false;
    for (int c = 0; c < 4; ++c) {
      const double D = cornerDepth[4 * k + static_cast<std::size_t>(c)];
      if (std::abs(planeDepth(p, cornerRay(x + kCornerX[c], y + kCornerY[c])) - D) > 1e-7 * D) return false;
    }
    return true;
  };
  std::vector<bool> covered(pixels);
  auto newVertex = [&](const dvec3& p) {
    const auto i = static_cast<unsigned>(vertices.size() / 3);
    const vec3 v(p);
    vertices.insert(vertices.end(), {v.x, v.y, v.z});
    return i;
  };
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const std::size_t k = index(x, y);
      if (sky[k] || covered[k]) continue;
      if (clamped[k]) {
        add(vertex(k, 0), vertex(k, 1), vertex(k, 2));
        add(vertex(k, 0), vertex(k, 2), vertex(k, 3));
        covered[k] = true;
        continue;
      }
      const PlaneOf& p = plane[k];
      int x1 = x + 1;
      while (x1 < width && !covered[index(x1, y)] && onPlane(p, x1, y)) ++x1;
      int y1 = y + 1;
      for (; y1 < height; ++y1) {
        bool all = true;
        for (int i = x; i < x1 && all; ++i) all = !covered[index(i, y1)] && onPlane(p, i, y1);
        if (!all) break;
      }
      for (int j = y; j < y1; ++j)
        for (int i = x; i < x1; ++i) covered[index(i, j)] = true;
      if (x1 == x + 1 && y1 == y + 1) {
        add(vertex(k, 0), vertex(k, 1), vertex(k, 2));
        add(vertex(k, 0), vertex(k, 2), vertex(k, 3));
        continue;
      }
      unsigned corner[4];
      for (int c = 0; c < 4; ++c) {
        const dvec3& w = cornerRay(kCornerX[c] ? x1 : x, kCornerY[c] ? y1 : y);
        corner[c] = newVertex(eye + planeDepth(p, w) * w);
      }
      add(corner[0], corner[1], corner[2]);
      add(corner[0], corner[2], corner[3]);
    }
  }
  // Walls, merged the same way: along one side plane (between two columns, or two rows) a
  // run of pixel pairs whose two sides stay on one plane each (or sky, at `far`) has the same
  // two lines on it, so one quad covers the run. Silhouettes of planar objects are a few
  // quads; a wall's every triangle costs the rays passing near it.
  struct Side {
    bool sky;
    const PlaneOf* plane;
  };
  auto sideOf = [&](std::size_t k) { return Side{sky[k], &plane[k]}; };
  auto sideDepth = [&](const Side& side, const dvec3& w) { return side.sky ? far : planeDepth(*side.plane, w); };
  auto matches = [&](const Side& side, int x, int y) {
    return side.sky ? bool(sky[index(x, y)]) : onPlane(*side.plane, x, y);
  };
  auto depthGap = [&](unsigned a, unsigned b) { return double(cornerDepth[a]) - cornerDepth[b]; };
  auto coincide = [&](unsigned a1, unsigned a2, unsigned b1, unsigned b2) {
    const double scale = 1e-7 * std::max({double(cornerDepth[a1]), double(cornerDepth[a2]), 1e-30});
    return std::abs(depthGap(a1, b1)) <= scale && std::abs(depthGap(a2, b2)) <= scale;
  };
  // One side plane's walls: pair i of `count` has edge (a1, a2) on its first pixel and (b1, b2)
  // on its second; first(i), second(i) are the pixels, rayAt(i) the corner ray where pair i
  // starts (pair i ends where pair i + 1 starts).
  auto walls = [&](int count, auto&& edge, auto&& first, auto&& second, auto&& rayAt) {
    for (int i = 0; i < count;) {
      const std::size_t ka = index(first(i).x, first(i).y), kb = index(second(i).x, second(i).y);
      unsigned a1, a2, b1, b2;
      edge(i, a1, a2, b1, b2);
      if ((sky[ka] && sky[kb]) || coincide(a1, a2, b1, b2)) {
        ++i;
        continue;
      }
      const double g1 = depthGap(a1, b1), g2 = depthGap(a2, b2);
      if (clamped[ka] || clamped[kb] || g1 * g2 < 0.0) {
        wall(a1, a2, b1, b2);
        ++i;
        continue;
      }
      const Side A = sideOf(ka), B = sideOf(kb);
      int j = i + 1;
      for (; j < count; ++j) {
        if (!matches(A, first(j).x, first(j).y) || !matches(B, second(j).x, second(j).y)) break;
        unsigned c1, c2, d1, d2;
        edge(j, c1, c2, d1, d2);
        const double h1 = depthGap(c1, d1), h2 = depthGap(c2, d2);
        if (coincide(c1, c2, d1, d2) || h1 * h2 < 0.0 || h1 * g1 < 0.0) break;
      }
      if (j == i + 1) {
        wall(a1, a2, b1, b2);
      } else {
        const dvec3 &w1 = rayAt(i), &w2 = rayAt(j);
        const unsigned p1 = newVertex(eye + sideDepth(A, w1) * w1), p2 = newVertex(eye + sideDepth(A, w2) * w2);
        const unsigned q1 = newVertex(eye + sideDepth(B, w1) * w1), q2 = newVertex(eye + sideDepth(B, w2) * w2);
        add(p1, p2, q2);
        add(p1, q2, q1);
      }
      i = j;
    }
  };
  for (int x = 0; x + 1 < width; ++x) {  // between columns x and x + 1, down the rows
    walls(
        height,
        [&](int y, unsigned& a1, unsigned& a2, unsigned& b1, unsigned& b2) {
          const std::size_t k = index(x, y);
          a1 = vertex(k, 1), a2 = vertex(k, 2), b1 = vertex(k + 1, 0), b2 = vertex(k + 1, 3);
        },
        [&](int y) { return ivec2(x, y); }, [&](int y) { return ivec2(x + 1, y); },
        [&](int y) -> const dvec3& { return cornerRay(x + 1, y); });
  }
  for (int y = 0; y + 1 < height; ++y) {  // between rows y and y + 1, along the columns
    walls(
        width,
        [&](int x, unsigned& a1, unsigned& a2, unsigned& b1, unsigned& b2) {
          const std::size_t k = index(x, y), below = index(x, y + 1);
          a1 = vertex(k, 3), a2 = vertex(k, 2), b1 = vertex(below, 0), b2 = vertex(below, 1);
        },
        [&](int x) { return ivec2(x, y); }, [&](int x) { return ivec2(x, y + 1); },
        [&](int x) -> const dvec3& { return cornerRay(x, y + 1); });
  }
  triangles_ = triangles.size() / 3;

  scene_ = rtcNewScene(device_.handle());
  // Robust: patches and walls share their edges' vertices exactly, so no ray slips between.
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geom = rtcNewGeometry(device_.handle(), RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                         3 * sizeof(float), vertices.size() / 3));
  auto* i = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                            3 * sizeof(unsigned), triangles_));
  device_.check("allocating the height-field mesh");
  FXT_CHECK(v != nullptr && i != nullptr);
  std::copy(vertices.begin(), vertices.end(), v);
  std::copy(triangles.begin(), triangles.end(), i);
  rtcCommitGeometry(geom);
  rtcAttachGeometry(scene_, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(scene_);
  device_.check("building the height-field BVH");
  native16_ = rtcGetDeviceProperty(device_.handle(), RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED) != 0;
}

HeightFieldMesh::~HeightFieldMesh() {
  if (scene_) rtcReleaseScene(scene_);
}

}  // namespace fxt
