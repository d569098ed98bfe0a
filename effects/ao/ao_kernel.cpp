#include "effects/ao/ao_kernel.h"

#include <cmath>
#include <numbers>
#include <numeric>

#include "core/error.h"

namespace fxt {

namespace {

// The 4 x 4 tile's strata of the rotation range, row by row: 4 a + b for two orthogonal Latin
// squares a and b, so every row and every column of the tile holds one angle from each quarter
// of the range, and a blur over 4 pixels along either axis sees the whole range.
constexpr int kRotationStrata[FXT_AO_ROTATIONS] = {0, 5, 10, 15, 6, 3, 12, 9, 11, 14, 1, 4, 13, 8, 7, 2};

constexpr double kGoldenFraction = 0.38196601125010515;  // (3 - sqrt 5) / 2

double distanceToGolden(double step) {
  return std::min(std::abs(step - kGoldenFraction), std::abs(step - (1.0 - kGoldenFraction)));
}

}  // namespace

double aoSpiralTurns(int positions, bool mirrored) {
  FXT_CHECK(positions >= 1);
  // Turns T = numerator / denominator; the step between taps i and i + 1 is, as a fraction of
  // the range that counts, (numerator mod N) / N in both cases.
  const int denominator = mirrored ? 2 : 1;
  int best = 1;
  double bestDistance = 2.0;
  for (int numerator = 1; numerator <= denominator * positions; ++numerator) {
    if (mirrored && numerator % 2 == 0) continue;
    if (std::gcd(numerator, positions) != 1) continue;
    const double step = static_cast<double>(numerator % positions) / positions;
    const double distance = distanceToGolden(step);
    if (distance < bestDistance) {
      best = numerator;
      bestDistance = distance;
    }
  }
  return static_cast<double>(best) / denominator;
}

int aoSpiralPositions(const AoEffectSettings& s) { return s.mirroredTaps ? s.taps / 2 : s.taps; }

AoKernel aoKernel(const AoEffectSettings& s) {
  AoKernel k;
  const int positions = aoSpiralPositions(s);
  FXT_CHECK(positions >= 1 && positions <= FXT_AO_MAX_TAPS);
  k.spiralTurns = s.spiralTurns ? *s.spiralTurns : aoSpiralTurns(positions, s.mirroredTaps);
  const double twoPi = 2.0 * std::numbers::pi;
  for (int i = 0; i < positions; ++i) {
    const double alpha = (i + 0.5) / positions;
    const double angle = twoPi * k.spiralTurns * alpha;
    k.tapAlpha.push_back(alpha);
    k.tapDirections.emplace_back(std::cos(angle), std::sin(angle));
  }
  // A mirrored pattern repeats after half a turn, so its rotations span half a turn.
  const double range = s.mirroredTaps ? std::numbers::pi : twoPi;
  for (int cell = 0; cell < FXT_AO_ROTATIONS; ++cell) {
    const double angle = range * (kRotationStrata[cell] + 0.5) / FXT_AO_ROTATIONS;
    k.rotations[static_cast<std::size_t>(cell)] = {std::cos(angle), std::sin(angle)};
  }
  // A Gaussian whose sigma grows with the radius, (R + 1) / 2: the outermost taps weigh
  // exp(-2 (R / (R + 1))^2), ~0.2 to 0.3, enough to widen the filter, little enough to fade.
  const double sigma = 0.5 * (s.blurRadius + 1);
  for (int r = 0; r <= s.blurRadius; ++r) {
    const double u = r / sigma;
    k.blurWeights.push_back(std::exp(-0.5 * u * u));
  }
  return k;
}

}  // namespace fxt
