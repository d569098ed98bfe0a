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

  // How deep the occluder must reach near each pixel. A ray of length <= reach that gets to
  // depth D at some point started at depth >= D - reach and stayed that deep along the way
  // (depth is linear along it), so on screen it moved at most about 2 f reach / (D - reach)
  // pixels (2: lateral positions up to the edge of the view). Below pixel q, any depth
  // beyond reach past the deepest pixel within 2 f reach / depth_q + 2 of it is never asked
  // about: walls to the sky and cut-off planes end there instead of at `far` (a 4 km sliver
  // costs every ray whose path its box meets).
  const double focal = camera.focalPixels();
  std::vector<std::vector<float>> deepestIn{std::vector<float>(depth.size())};
  std::vector<int> levelWidth{width};
  for (std::size_t k = 0; k < depth.size(); ++k) deepestIn[0][k] = std::isfinite(depth[k]) ? depth[k] : -kInfinity;
  for (int w = width, h = height; w > 1 || h > 1;) {
    const int nw = (w + 1) / 2, nh = (h + 1) / 2;
    const std::vector<float>& fine = deepestIn.back();
    std::vector<float> coarse(static_cast<std::size_t>(nw) * static_cast<std::size_t>(nh), -kInfinity);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        float& c = coarse[static_cast<std::size_t>(y / 2) * static_cast<std::size_t>(nw) + static_cast<std::size_t>(x / 2)];
        c = std::max(c, fine[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)]);
      }
    }
    deepestIn.push_back(std::move(coarse));
    levelWidth.push_back(nw);
    w = nw, h = nh;
  }
  auto deepestAround = [&](int x, int y, int radius) {
    const int x0 = std::max(0, x - radius), x1 = std::min(width - 1, x + radius);
    const int y0 = std::max(0, y - radius), y1 = std::min(height - 1, y + radius);
    std::size_t k = 0;  // the finest level where the window spans at most two blocks each way
    while (((x1 >> k) - (x0 >> k)) > 1 || ((y1 >> k) - (y0 >> k)) > 1) ++k;
    float d = -kInfinity;
    for (int by = y0 >> k; by <= (y1 >> k); ++by)
      for (int bx = x0 >> k; bx <= (x1 >> k); ++bx)
        d = std::max(d, deepestIn[k][static_cast<std::size_t>(by) * static_cast<std::size_t>(levelWidth[k]) + static_cast<std::size_t>(bx)]);
    return double(d);
  };
  const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  std::vector<double> reachDepth(pixels, far);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const std::size_t k = static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x);
      if (!std::isfinite(depth[k])) continue;
      const double pixelsAway = std::min(2.0 * focal * reach / std::max(double(depth[k]), 1e-30) + 2.0, double(width + height));
      reachDepth[k] = std::min(far, deepestAround(x, y, static_cast<int>(std::ceil(pixelsAway))) + reach);
    }
  }
  // Sky has no occluder; its corners bound the walls of its neighbours, so they go as deep
  // as the deepest of those needs.
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const std::size_t k = static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x);
      if (std::isfinite(depth[k])) continue;
      double d = 0.0;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= width || ny >= height) continue;
          const std::size_t nk = static_cast<std::size_t>(ny) * static_cast<std::size_t>(width) + static_cast<std::size_t>(nx);
          if (std::isfinite(depth[nk])) d = std::max(d, reachDepth[nk]);
        }
      }
      reachDepth[k] = d > 0.0 ? d : far;
    }
  }

  // Each pixel's plane n.(p - q) = -offset on its four corner rays: depth (h - offset) / g,
  // h = n.(q - eye), g = n.w. Where g >= 0 the ray never goes behind the plane; there, and
  // past the depth rays reach, the corner is at that depth. Sky: every corner there.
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
        double D = reachDepth[k];
        if (!sky[k]) {
          const double exact = planeDepth(plane[k], w);
          D = std::clamp(exact, 1e-9 * far, reachDepth[k]);
          if (D != exact) clamped[k] = true;
        }
        cornerDepth[4 * k + static_cast<std::size_t>(c)] = static_cast<float>(D);
        const vec3 v(eye + D * w);
        std::copy(&v.x, &v.x + 3, &vertices[(4 * k + static_cast<std::size_t>(c)) * 3]);
      }
    }
  }

  // Embree quads (a triangle: its last vertex twice). Patches lie on their pixels' plane and
  // walls on a side plane through the eye, so the diagonal Embree splits a quad on does not
  // matter; one quad is one primitive where two triangles were two. A clamped pixel's corners
  // are not on one plane: it stays two triangles, split as before.
  std::vector<unsigned> quads;
  quads.reserve(pixels * 4 * 3);
  auto vertex = [](std::size_t k, int c) { return static_cast<unsigned>(4 * k + static_cast<std::size_t>(c)); };
  auto quad = [&](unsigned a, unsigned b, unsigned c, unsigned d) { quads.insert(quads.end(), {a, b, c, d}); };
  auto triangle = [&](unsigned a, unsigned b, unsigned c) { quad(a, b, c, c); };
  auto index = [&](int x, int y) { return static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x); };
  // One plane, as far as the occluder goes: two pixels' boundaries closer than a quarter of
  // their ray offsets. Pixels on one geometric plane differ by their offsets alone (they grow
  // with the distance from the origin), micro-steps a ray starting an offset above its own
  // plane cannot tell from none; a plane shifted by that much is the same occluder.
  auto tolerance = [&](std::size_t a, std::size_t b) {
    return 0.25 * std::min(sky[a] ? 0.0 : plane[a].offset, sky[b] ? 0.0 : plane[b].offset);
  };
  auto rayOf = [&](unsigned v) -> const dvec3& {
    const std::size_t k = v / 4;
    const int c = static_cast<int>(v % 4), x = static_cast<int>(k % static_cast<std::size_t>(width));
    const int y = static_cast<int>(k / static_cast<std::size_t>(width));
    return cornerRay(x + kCornerX[c], y + kCornerY[c]);
  };
  auto close = [&](unsigned a, unsigned b) {
    return std::abs(double(cornerDepth[a]) - cornerDepth[b]) * glm::length(rayOf(a)) <= tolerance(a / 4, b / 4);
  };
  auto wall = [&](unsigned a1, unsigned a2, unsigned b1, unsigned b2) {
    const double d1 = double(cornerDepth[a1]) - cornerDepth[b1], d2 = double(cornerDepth[a2]) - cornerDepth[b2];
    const double scale = 1e-7 * std::max({double(cornerDepth[a1]), double(cornerDepth[a2]), 1e-30});
    if (std::abs(d1) <= scale && std::abs(d2) <= scale) return;
    if (d1 * d2 >= 0.0) {
      quad(a1, a2, b2, b1);
      return;
    }
    const double t = d1 / (d1 - d2);
    const auto x = static_cast<unsigned>(vertices.size() / 3);
    for (int i = 0; i < 3; ++i) {
      vertices.push_back(static_cast<float>((1.0 - t) * vertices[a1 * 3 + static_cast<unsigned>(i)] +
                                            t * vertices[a2 * 3 + static_cast<unsigned>(i)]));
    }
    triangle(a1, x, b1);
    triangle(x, a2, b2);
  };
  // Patches: pixels on one plane (their corners within the tolerance above of its boundary,
  // as the walls between them are dropped) share one quad over the rectangle they fill,
  // found greedily (a run along the row, then the rows below it while the whole run
  // matches). Planar scenes need a handful of quads instead of two triangles a pixel.
  auto onPlane = [&](const PlaneOf& p, int x, int y) {
    const std::size_t k = index(x, y);
    if (sky[k] || clamped[k]) return false;
    const double tol = 0.25 * std::min(p.offset, plane[k].offset);
    for (int c = 0; c < 4; ++c) {
      const dvec3& w = cornerRay(x + kCornerX[c], y + kCornerY[c]);
      const double D = cornerDepth[4 * k + static_cast<std::size_t>(c)];
      if (std::abs(planeDepth(p, w) - D) * glm::length(w) > tol) return false;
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
        triangle(vertex(k, 0), vertex(k, 1), vertex(k, 2));
        triangle(vertex(k, 0), vertex(k, 2), vertex(k, 3));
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
        quad(vertex(k, 0), vertex(k, 1), vertex(k, 2), vertex(k, 3));
        continue;
      }
      unsigned corner[4];
      for (int c = 0; c < 4; ++c) {
        const dvec3& w = cornerRay(kCornerX[c] ? x1 : x, kCornerY[c] ? y1 : y);
        corner[c] = newVertex(eye + planeDepth(p, w) * w);
      }
      quad(corner[0], corner[1], corner[2], corner[3]);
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
  // (A sky side of a run: as deep as the deepest of the run's sky pixels needs.)
  double skyDepth = far;
  auto sideDepth = [&](const Side& side, const dvec3& w) { return side.sky ? skyDepth : planeDepth(*side.plane, w); };
  auto matches = [&](const Side& side, int x, int y) {
    return side.sky ? bool(sky[index(x, y)]) : onPlane(*side.plane, x, y);
  };
  auto depthGap = [&](unsigned a, unsigned b) { return double(cornerDepth[a]) - cornerDepth[b]; };
  auto coincide = [&](unsigned a1, unsigned a2, unsigned b1, unsigned b2) { return close(a1, b1) && close(a2, b2); };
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
        skyDepth = 0.0;
        for (int r = i; r < j; ++r) {
          for (const ivec2 p : {first(r), second(r)}) {
            const std::size_t pk = index(p.x, p.y);
            if (sky[pk]) skyDepth = std::max(skyDepth, reachDepth[pk]);
          }
        }
        const dvec3 &w1 = rayAt(i), &w2 = rayAt(j);
        const unsigned p1 = newVertex(eye + sideDepth(A, w1) * w1), p2 = newVertex(eye + sideDepth(A, w2) * w2);
        const unsigned q1 = newVertex(eye + sideDepth(B, w1) * w1), q2 = newVertex(eye + sideDepth(B, w2) * w2);
        quad(p1, p2, q2, q1);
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
  quads_ = quads.size() / 4;

  scene_ = rtcNewScene(device_.handle());
  // Not RTC_SCENE_FLAG_ROBUST: its conservative traversal cost 1.3x the time per ray here,
  // and on these planar quads with shared vertices it changed no pixel (bench/README.md).
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
  // Handed to Embree as triangle pairs, split as its quads are ((v0, v1, v3) and (v2, v3,
  // v1)): its triangle intersector took 0.85x the time of its quad one over the same surfaces
  // on an AMD EPYC (AVX2), and the images differ by float rounding where a ray meets an edge
  // (bench/README.md). A quad that is a triangle (its last vertex twice) is one.
  std::vector<unsigned> tris;
  tris.reserve(quads.size() / 4 * 6);
  for (std::size_t q = 0; q < quads_; ++q) {
    const unsigned* c = &quads[4 * q];
    tris.insert(tris.end(), {c[0], c[1], c[3]});
    if (c[2] != c[3]) tris.insert(tris.end(), {c[2], c[3], c[1]});
  }
  RTCGeometry geom = rtcNewGeometry(device_.handle(), RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                         3 * sizeof(float), vertices.size() / 3));
  auto* i = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                            3 * sizeof(unsigned), tris.size() / 3));
  device_.check("allocating the height-field mesh");
  FXT_CHECK(v != nullptr && i != nullptr);
  std::copy(vertices.begin(), vertices.end(), v);
  std::copy(tris.begin(), tris.end(), i);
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
