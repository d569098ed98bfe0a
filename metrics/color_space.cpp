#include "metrics/color_space.h"

#include <cmath>

namespace fxt::metrics {

namespace {

// Linear sRGB -> XYZ, from the sRGB primaries (0.64, 0.33), (0.30, 0.60), (0.15, 0.06) and the
// D65 white (0.3127, 0.3290); rows are X, Y, Z. The inverse is the matrix inverse of it.
constexpr double kRgbToXyz[3][3] = {{0.4123907993, 0.3575843394, 0.1804807884},
                                    {0.2126390059, 0.7151686788, 0.0721923154},
                                    {0.0193308187, 0.1191947798, 0.9505321522}};
constexpr double kXyzToRgb[3][3] = {{3.2409699419, -1.5373831776, -0.4986107603},
                                    {-0.9692436363, 1.8759675015, 0.0415550574},
                                    {0.0556300797, -0.2039769589, 1.0569715142}};

dvec3 multiply(const double (&m)[3][3], const dvec3& v) {
  return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z,
          m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
          m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
}

// CIELAB's cube root with its linear toe below (6/29)^3.
double labCurve(double t) {
  constexpr double kDelta = 6.0 / 29.0;
  if (t > kDelta * kDelta * kDelta) return std::cbrt(t);
  return t / (3.0 * kDelta * kDelta) + 4.0 / 29.0;
}

}  // namespace

double srgbToLinearValue(double encoded) {
  if (encoded <= 0.04045) return encoded / 12.92;
  return std::pow((encoded + 0.055) / 1.055, 2.4);
}

dvec3 linearSrgbToXyz(const dvec3& rgb) { return multiply(kRgbToXyz, rgb); }
dvec3 xyzToLinearSrgb(const dvec3& xyz) { return multiply(kXyzToRgb, xyz); }
dvec3 whiteXyz() { return linearSrgbToXyz(dvec3(1.0)); }

dvec3 xyzToYcxcz(const dvec3& xyz) {
  const dvec3 n = xyz / whiteXyz();
  return {116.0 * n.y - 16.0, 500.0 * (n.x - n.y), 200.0 * (n.y - n.z)};
}

dvec3 ycxczToXyz(const dvec3& ycxcz) {
  const double y = (ycxcz.x + 16.0) / 116.0;
  const double x = y + ycxcz.y / 500.0;
  const double z = y - ycxcz.z / 200.0;
  return dvec3(x, y, z) * whiteXyz();
}

dvec3 xyzToCielab(const dvec3& xyz) {
  const dvec3 n = xyz / whiteXyz();
  const double fx = labCurve(n.x), fy = labCurve(n.y), fz = labCurve(n.z);
  return {116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)};
}

}  // namespace fxt::metrics
