#include "effects/ao/production_formats.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "shaders/ao/ao_shared.h"

namespace fxt {

double deviceDepth(double z, double nearPlane, double farPlane, bool reversed) {
  const double zc = std::clamp(z, nearPlane, farPlane);
  const double span = zc * (farPlane - nearPlane);
  return reversed ? nearPlane * (farPlane - zc) / span : farPlane * (zc - nearPlane) / span;
}

float storedDepth(double d, DepthFormat format) {
  FXT_CHECK_MSG(format != DepthFormat::Linear, "storedDepth of a linear depth");
  FXT_CHECK_MSG(d >= 0.0 && d <= 1.0, "device depth {}", d);
  if (format == DepthFormat::D24) {
    constexpr double kSteps = 16777215.0;  // 2^24 - 1
    return static_cast<float>(std::nearbyint(d * kSteps) / kSteps);
  }
  return static_cast<float>(d);
}

glm::vec2 octahedralEncode8(const glm::dvec3& n) {
  // What the float path's safeNormalize would replace, this one replaces alike.
  const double n2 = n.x * n.x + n.y * n.y + n.z * n.z;
  if (!(n2 > shader::kAoMinNormal2 && n2 < shader::kAoMaxNormal2)) return {0.5f, 0.5f};  // (0, 0, 1)
  const double l1 = std::abs(n.x) + std::abs(n.y) + std::abs(n.z);
  glm::dvec2 p(n.x / l1, n.y / l1);
  if (n.z < 0.0) {
    // The lower half folds over the diagonals onto the corners of the square.
    const auto signOf = [](double v) { return v >= 0.0 ? 1.0 : -1.0; };
    p = {(1.0 - std::abs(p.y)) * signOf(p.x), (1.0 - std::abs(p.x)) * signOf(p.y)};
  }
  const auto unorm8 = [](double f) {
    return static_cast<float>(std::nearbyint((f * 0.5 + 0.5) * 255.0) / 255.0);
  };
  return {unorm8(p.x), unorm8(p.y)};
}

}  // namespace fxt
