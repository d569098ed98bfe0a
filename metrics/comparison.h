// One comparison of a candidate (a shader's output) against its reference (the ground truth):
// a config in, a result struct out, one row of numbers per mask, and on request the error maps
// as an image that core's writeExr writes. The one entry point the app's verbs call.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "core/image.h"
#include "metrics/affine_fit.h"
#include "metrics/error_stats.h"
#include "metrics/flip.h"
#include "metrics/mask.h"
#include "metrics/noise_aware.h"

namespace fxt::metrics {

// Error-map channel names.
namespace errormap {
inline constexpr const char* kSigned = "error.signed";  // candidate - reference, channel mean
inline constexpr const char* kAbs = "error.abs";        // |candidate - reference|, channel mean
inline constexpr const char* kFlip = "error.flip";      // LDR-FLIP dE
}  // namespace errormap

// What to do with a non-finite candidate value where the reference has a value.
enum class NonFinitePolicy {
  kReject,   // throw fxt::Error naming the channel, the pixel and the count: a shader bug
  kExclude,  // drop those pixels from every mask and count them (sweeps over risky settings)
};

struct MetricSelection {
  bool errorStats = true;  // RMSE, MAE, bias, max, p50/p95/p99, PSNR
  bool ssim = true;
  bool flip = true;  // needs 1 (grey) or 3 (RGB) channels
  bool affineFit = true;
  // The noise-aware MSE runs when ComparisonConfig::referenceStderrChannels names channels.
};

struct ComparisonConfig {
  std::vector<std::string> referenceChannels;  // e.g. {"ao.V"} or {"color.R", "color.G", "color.B"}
  std::vector<std::string> candidateChannels;  // same count and order; empty: the same names
  std::vector<std::string> referenceStderrChannels;  // one per reference channel ({"ao.stderr"}),
                                                     // or empty: no noise-aware MSE
  // One row each, intersected with the valid pixels (finite reference and stderr; see
  // ComparisonResult::validPixels). Built by the caller (mask.h). Empty: one row, "valid".
  std::vector<Mask> masks;
  MetricSelection metrics;
  double peak = 1.0;  // PSNR's peak and SSIM's dynamic range L, channels' unit, (0, inf)
  FlipSettings flip;  // pixels per degree, input encoding
  // FLIP filters over every pixel, so where there is no value (sky) both images get this one,
  // in [0, 1]; identical in both, it adds no difference of its own. 1 = unoccluded for AO.
  float flipFill = 1.0f;
  NoiseAwareSettings noiseAware;
  NonFinitePolicy candidateNonFinite = NonFinitePolicy::kReject;
  bool errorMaps = false;  // fill ComparisonResult::errorMaps
};

struct ComparisonRow {
  std::string mask;
  std::size_t pixels = 0;  // pixels of the mask that are valid
  // Each is empty when not selected, or when `pixels` is 0 (a scene without motion has no
  // moving pixels: no numbers, rather than made-up ones).
  std::optional<ErrorStats> error;
  std::optional<double> ssim;  // mean of the SSIM map over the row's pixels
  std::optional<double> flip;  // mean of the FLIP map over the row's pixels
  std::optional<NoiseAwareMse> noiseAware;
  std::optional<AffineFit> affine;
};

struct ComparisonResult {
  std::size_t validPixels = 0;  // finite reference (and stderr); finite candidate under kExclude
  std::size_t nonFiniteCandidatePixels = 0;  // dropped under kExclude (0 under kReject)
  std::vector<ComparisonRow> rows;           // in ComparisonConfig::masks order
  // error.signed, error.abs and (if FLIP ran) error.flip; NaN where not valid, as the truth.
  std::optional<Image> errorMaps;
};

// Throws fxt::Error for a bad config, a missing channel, mismatched sizes (naming both), a
// mask of the wrong size, and under kReject a non-finite candidate value where the reference
// is valid.
ComparisonResult compare(const Image& reference, const Image& candidate,
                         const ComparisonConfig& config);

}  // namespace fxt::metrics
