// LDR-FLIP: the per-pixel perceived difference, in [0, 1], between a reference and a test image
// shown alternately ("flipped") at a given viewing distance. Andersson, Nilsson,
// Akenine-Moller, Oskarsson, Astrom & Fairchild 2020, "FLIP: A Difference Evaluator for
// Alternating Images", Proc. ACM Comput. Graph. Interact. Tech. 3(2) (HPG 2020). Stages:
//   1. input      sRGB-encoded or linear values, clamped to [0, 1] -> linear sRGB -> YyCxCz
//   2. colour     spatial contrast-sensitivity filters per opponent channel; back to linear RGB
//                 clamped to [0, 1]; CIELAB; Hunt adjustment; HyAB distance; remapped to
//                 [0, 1] through the power q_c and the breakpoints p_c, p_t below c_max
//   3. features   edges (1st Gaussian derivative) and points (2nd) of the achromatic channel,
//                 the larger of their magnitude differences, to the power q_f
//   4. combine    dE = dE_c ^ (1 - dE_f)
// Checked against NVIDIA's flip-evaluator 1.7 in tests/metrics/flip_parity_test.cpp.
#pragma once

#include <vector>

#include "metrics/channel_set.h"

namespace fxt::metrics {

// How the observer sees the display; FLIP's default is 0.7 m from a 0.7 m wide 3840 px
// monitor, about 67 pixels per degree.
struct ViewingConditions {
  double distanceMeters = 0.7;       // eye to screen, (0, inf)
  double displayWidthPixels = 3840;  // (0, inf)
  double displayWidthMeters = 0.7;   // (0, inf)
};

// Pixels per degree of visual angle: distance * (pixels / width) * pi / 180.
double pixelsPerDegree(const ViewingConditions& viewing);

enum class ColorEncoding {
  kLinear,  // linear values (fxtruth's images: AO visibility, linear colour)
  kSrgb,    // sRGB-encoded values (an 8-bit PNG read as k / 255)
};

struct FlipSettings {
  double pixelsPerDegree = metrics::pixelsPerDegree(ViewingConditions{});  // (0, 1000]
  ColorEncoding encoding = ColorEncoding::kLinear;
};

struct FlipResult {
  int width = 0;
  int height = 0;
  std::vector<float> map;                // dE per pixel, [0, 1]
  std::vector<float> colorDifference;    // dE_c (stage 2), [0, 1]
  std::vector<float> featureDifference;  // dE_f (stage 3), [0, 1]
  double mean = 0.0;                     // of `map` over all pixels
};

// One channel is grey (R = G = B), three are R, G, B. LDR-FLIP takes values in [0, 1]: larger
// or negative ones are clamped. Throws fxt::Error for other channel counts, mismatched shapes,
// a non-finite value anywhere (fill the no-data pixels first), or a bad pixels-per-degree.
FlipResult flip(const ChannelSet& reference, const ChannelSet& test,
                const FlipSettings& settings = {});

}  // namespace fxt::metrics
