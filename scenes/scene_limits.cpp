#include "scenes/scene_limits.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "core/error.h"

namespace fxt::limits {

namespace {

const char* kSee = "see 'Limits' in docs/scene-format.md";

// Per-axis scales of the linear part: the diagonal of its Gram-Schmidt QR factor, as
// groundtruth's DecomposedTransform::fromMatrix computes it for Embree.
dvec3 axisScales(const dmat4& m) {
  const glm::dmat3 a(m);
  dvec3 u;
  u.x = glm::length(a[0]);
  const dvec3 q0 = u.x > 0.0 ? a[0] / u.x : dvec3(0.0);
  const dvec3 c1 = a[1] - glm::dot(q0, a[1]) * q0;
  u.y = glm::length(c1);
  const dvec3 q1 = u.y > 0.0 ? c1 / u.y : dvec3(0.0);
  const dvec3 c2 = a[2] - glm::dot(q0, a[2]) * q0 - glm::dot(q1, a[2]) * q1;
  u.z = glm::length(c2);
  return u;
}

bool finiteMatrix(const dmat4& m) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(m[c][r])) return false;
  return true;
}

template <typename T>
void addKeyTimes(const Keyframes<T>& k, double t0, double t1, std::set<double>& times) {
  for (double t : k.times) {
    if (t > t0 && t < t1) times.insert(t);
  }
}

// The times at which the world transform of `node` is checked: the shutter's ends and center,
// 16 equal intervals, and every key of the node or an ancestor inside the shutter (constant-rate
// motion and linear keys are extreme at those; the uniform probes catch orbits of nested nodes).
std::set<double> probeTimes(const Scene& scene, int node) {
  const double t0 = scene.shutter.open();
  const double t1 = scene.shutter.close();
  std::set<double> times{scene.shutter.center};
  if (!(t1 > t0)) return times;
  constexpr int kIntervals = 16;
  for (int i = 0; i <= kIntervals; ++i) times.insert(t0 + (t1 - t0) * i / kIntervals);
  for (int n = node; n >= 0; n = scene.nodes[static_cast<std::size_t>(n)].parent) {
    const TransformTrack& track = scene.nodes[static_cast<std::size_t>(n)].track;
    addKeyTimes(track.translationKeys, t0, t1, times);
    addKeyTimes(track.rotationKeys, t0, t1, times);
    addKeyTimes(track.scaleKeys, t0, t1, times);
  }
  return times;
}

void checkWorldTransform(const dmat4& m, double t, const std::string& what) {
  if (!finiteMatrix(m)) {
    throw makeError("{}: the world transform at t = {} is not finite ({})", what, t, kSee);
  }
  const dvec3 s = axisScales(m);
  for (int i = 0; i < 3; ++i) {
    if (!(s[i] >= kMinWorldScale && s[i] <= kMaxWorldScale)) {
      throw makeError("{}: at t = {} the composed world transform scales axis {} by {}, outside "
                      "[{}, {}] ({})",
                      what, t, i, s[i], kMinWorldScale, kMaxWorldScale, kSee);
    }
  }
}

void checkWorldPoint(const dvec3& p, double t, const std::string& what, const char* role) {
  for (int i = 0; i < 3; ++i) {
    if (!(std::abs(p[i]) <= kMaxWorldCoordinate)) {
      throw makeError("{}: at t = {} its {} reaches {} = {} m, beyond |x| <= {} m ({})", what, t,
                      role, "xyz"[i], p[i], kMaxWorldCoordinate, kSee);
    }
  }
}

}  // namespace

void checkName(const std::string& name, const std::string& where) {
  if (name.size() > kMaxNameBytes) {
    throw makeError("{}: {} bytes is longer than the {} a name may have", where, name.size(),
                    kMaxNameBytes);
  }
  for (std::size_t i = 0; i < name.size(); ++i) {
    const auto c = static_cast<unsigned char>(name[i]);
    if (c < 0x20 || c == 0x7f) {
      throw makeError("{}: control character 0x{:02x} at byte {}: a name is printable text", where,
                      c, i);
    }
  }
}

void checkScale(const dvec3& s, const std::string& where) {
  for (int i = 0; i < 3; ++i) {
    const double a = std::abs(s[i]);
    if (!(a >= kMinScale && a <= kMaxScale)) {
      throw makeError("{}: component {} = {} is outside |s| in [{}, {}] (non-zero)", where, i,
                      s[i], kMinScale, kMaxScale);
    }
  }
}

void checkTranslation(const dvec3& t, double bound, const std::string& where) {
  for (int i = 0; i < 3; ++i) {
    if (!(std::abs(t[i]) <= bound)) {
      throw makeError("{}: component {} = {} is beyond |x| <= {}", where, i, t[i], bound);
    }
  }
}

void checkVelocity(const dvec3& v, const std::string& where) {
  for (int i = 0; i < 3; ++i) {
    if (!(std::abs(v[i]) <= kMaxSpeed)) {
      throw makeError("{}: component {} = {} m/frame is beyond |v| <= {} m/frame", where, i, v[i],
                      kMaxSpeed);
    }
  }
}

void checkDegrees(const dvec3& deg, const std::string& where) {
  for (int i = 0; i < 3; ++i) {
    if (!(std::abs(deg[i]) <= kMaxDegrees)) {
      throw makeError("{}: component {} = {} degrees is beyond |a| <= {}", where, i, deg[i],
                      kMaxDegrees);
    }
  }
}

void checkQuaternion(const dquat& q, const std::string& where) {
  const double c[4] = {q.x, q.y, q.z, q.w};
  for (double x : c) {
    if (!(std::abs(x) <= 1e6)) {
      throw makeError("{}: component {} is not a finite number of at most 1e6 in magnitude", where, x);
    }
  }
  if (!(glm::length(q) > 1e-6)) throw makeError("{}: zero quaternion", where);
}

void checkRadiance(const dvec3& c, const std::string& where) {
  for (int i = 0; i < 3; ++i) {
    if (!(c[i] >= 0.0 && c[i] <= kMaxRadiance)) {
      throw makeError("{}: component {} = {} is outside [0, {}] (linear radiance)", where, i, c[i],
                      kMaxRadiance);
    }
  }
}

void checkSceneMagnitudes(const Scene& scene, const std::string& where) {
  checkRadiance(dvec3(scene.background), where + ": background");
  if (!(scene.lighting.ambient >= 0.0 && scene.lighting.ambient <= kMaxRadiance &&
        scene.lighting.strength >= 0.0 && scene.lighting.strength <= kMaxRadiance)) {
    throw makeError("{}: lighting ambient {} and strength {} must lie in [0, {}]", where,
                    scene.lighting.ambient, scene.lighting.strength, kMaxRadiance);
  }
  if (!isFinite(scene.lighting.toLight)) throw makeError("{}: lighting direction is not finite", where);

  for (const Instance& inst : scene.instances) {
    const std::string what = fmt::format("{}: object '{}'", where, inst.name);
    const Mesh& mesh = scene.meshes[static_cast<std::size_t>(inst.mesh)];
    dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
    for (const vec3& p : mesh.positions) {
      lo = glm::min(lo, dvec3(p));
      hi = glm::max(hi, dvec3(p));
    }
    for (double t : probeTimes(scene, inst.node)) {
      const dmat4 m = scene.worldTransform(inst.node, t);
      checkWorldTransform(m, t, what);
      for (int c = 0; c < 8; ++c) {
        const dvec3 corner((c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z);
        checkWorldPoint(dvec3(m * dvec4(corner, 1.0)), t, what, "bounding box");
      }
    }
  }
  if (scene.camera.node >= 0) {
    const std::string what = fmt::format("{}: camera", where);
    for (double t : probeTimes(scene, scene.camera.node)) {
      const dmat4 m = scene.worldTransform(scene.camera.node, t);
      checkWorldTransform(m, t, what);
      checkWorldPoint(dvec3(m[3]), t, what, "position");
    }
  }
}

}  // namespace fxt::limits
