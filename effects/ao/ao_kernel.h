// The AO's sampling pattern, computed once per setting on the host in double: the spiral of tap
// positions (McGuire et al. 2012: tap i at fraction alpha_i = (i + 1/2) / N of the screen
// radius, at angle 2 pi T alpha_i for T turns), the 4 x 4 tile of per-pixel rotations, and the
// blur's spatial weights. The shader and the float twin get the same values rounded to float.
#pragma once

#include <glm/vec2.hpp>

#include <array>
#include <vector>

#include "effects/ao/ao_settings.h"
#include "shaders/ao/ao_shared.h"

namespace fxt {

struct AoKernel {
  double spiralTurns = 1.0;
  std::vector<glm::dvec2> tapDirections;  // per spiral position: unit vector before rotation
  std::vector<double> tapAlpha;           // per spiral position: fraction of the screen radius
  std::array<glm::dvec2, FXT_AO_ROTATIONS> rotations{};  // per tile cell 4 y + x: (cos, sin)
  std::vector<double> blurWeights;        // spatial weight of a blur tap r = 0..blurRadius px out
};

// The turn count when the settings leave it unset, for `positions` spiral positions. Taps must
// not line up ("aliasing"): the angles must spread evenly over the directions that count, all
// of them for a plain spiral, half of them when each tap is mirrored. A plain spiral does so for
// integer T coprime with N, a mirrored one for T = q / 2 with q odd and coprime with N (the N
// angles then hit every multiple of 2 pi / N, respectively pi / N, once). Among those, the T
// whose step between consecutive taps is nearest the golden-angle fraction (3 - sqrt 5) / 2 of
// that range, so that taps close in radius are far apart in angle; ties take the smaller T.
[[nodiscard]] double aoSpiralTurns(int positions, bool mirrored);

// Spiral positions per pixel: taps, or taps / 2 when mirrored.
[[nodiscard]] int aoSpiralPositions(const AoEffectSettings& settings);

// The whole pattern for validated settings.
[[nodiscard]] AoKernel aoKernel(const AoEffectSettings& settings);

}  // namespace fxt
