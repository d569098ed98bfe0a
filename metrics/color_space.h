// The colour spaces LDR-FLIP works in: the sRGB transfer curve, linear sRGB <-> CIE XYZ (D65),
// XYZ <-> YyCxCz (a linearized CIELAB, the opponent space its spatial filters run in) and
// XYZ -> CIELAB. White is linear sRGB (1, 1, 1), so a neutral grey has Cx = Cz = a* = b* = 0.
#pragma once

#include "core/math.h"

namespace fxt::metrics {

// IEC 61966-2-1 decoding of an sRGB-encoded value in [0, 1].
double srgbToLinearValue(double encoded);

dvec3 linearSrgbToXyz(const dvec3& rgb);
dvec3 xyzToLinearSrgb(const dvec3& xyz);
// The white point, linearSrgbToXyz(1, 1, 1): D65 with Y = 1.
dvec3 whiteXyz();

// YyCxCz (after Zhang & Wandell's S-CIELAB opponent space, linear in XYZ so that filtering is
// meaningful): Yy = 116 Y/Yw - 16, Cx = 500 (X/Xw - Y/Yw), Cz = 200 (Y/Yw - Z/Zw).
dvec3 xyzToYcxcz(const dvec3& xyz);
dvec3 ycxczToXyz(const dvec3& ycxcz);

// CIE 1976 L*a*b* relative to whiteXyz().
dvec3 xyzToCielab(const dvec3& xyz);

}  // namespace fxt::metrics
