#include "metrics/comparison.h"

#include <cmath>
#include <limits>

#include "core/error.h"
#include "metrics/channel_set.h"
#include "metrics/pooling.h"
#include "metrics/ssim.h"

namespace fxt::metrics {

namespace {

constexpr float kNoData = std::numeric_limits<float>::quiet_NaN();

void validate(const ComparisonConfig& config) {
  const auto n = config.referenceChannels.size();
  if (n == 0) throw makeError("comparison: no reference channels named");
  if (!config.candidateChannels.empty() && config.candidateChannels.size() != n) {
    throw makeError("comparison: {} reference channels but {} candidate channels", n,
                    config.candidateChannels.size());
  }
  if (!config.referenceStderrChannels.empty() && config.referenceStderrChannels.size() != n) {
    throw makeError("comparison: {} reference channels but {} reference stderr channels", n,
                    config.referenceStderrChannels.size());
  }
  if (!(config.peak > 0.0) || !std::isfinite(config.peak)) {
    throw makeError("comparison: peak {} must be in (0, inf)", config.peak);
  }
  if (!(config.flipFill >= 0.0f && config.flipFill <= 1.0f)) {
    throw makeError("comparison: flipFill {} must be in [0, 1]", config.flipFill);
  }
  if (config.metrics.flip && n != 1 && n != 3) {
    throw makeError("comparison: FLIP needs 1 or 3 channels, got {}; turn metrics.flip off", n);
  }
}

// Valid = the reference (and its stderr) has a value. A candidate value missing there is a
// shader bug: rejected, or excluded and counted, as the config says.
Mask validPixels(const ChannelSet& ref, const ChannelSet& cand, const ChannelSet* stderrs,
                 NonFinitePolicy policy, std::size_t& nonFiniteCandidate) {
  Mask valid("valid", ref.width, ref.height, true);
  auto clearNonFinite = [&](const ChannelSet& set) {
    for (const auto plane : set.planes) {
      for (std::size_t i = 0; i < plane.size(); ++i) {
        if (!std::isfinite(plane[i])) valid.set(i, false);
      }
    }
  };
  clearNonFinite(ref);
  if (stderrs) clearNonFinite(*stderrs);

  Mask badCandidate("non-finite candidate", ref.width, ref.height);
  std::size_t firstChannel = 0, firstPixel = ref.pixelCount();
  for (std::size_t c = 0; c < cand.channelCount(); ++c) {
    for (std::size_t i = 0; i < cand.pixelCount(); ++i) {
      if (valid[i] && !std::isfinite(cand.planes[c][i])) {
        badCandidate.set(i, true);
        if (i < firstPixel) firstPixel = i, firstChannel = c;
      }
    }
  }
  nonFiniteCandidate = badCandidate.count();
  if (nonFiniteCandidate != 0 && policy == NonFinitePolicy::kReject) {
    const auto w = static_cast<std::size_t>(ref.width);
    throw makeError(
        "candidate has {} non-finite pixels where the reference is valid (first: "
        "channel '{}' = {} at ({}, {}))",
        nonFiniteCandidate, cand.names[firstChannel], cand.planes[firstChannel][firstPixel],
        firstPixel % w, firstPixel / w);
  }
  return subtract(valid, badCandidate, "valid");
}

// A copy of the set with `fill` wherever `valid` is false, for the filters that need every
// pixel. The spans of `set` point into `storage`: movable (the buffers stay), never copied.
struct FilledSet {
  std::vector<std::vector<float>> storage;
  ChannelSet set;

  FilledSet() = default;
  FilledSet(FilledSet&&) = default;
  FilledSet(const FilledSet&) = delete;
  FilledSet& operator=(const FilledSet&) = delete;
};

FilledSet filled(const ChannelSet& in, const Mask& valid, float fill) {
  FilledSet out;
  out.set.width = in.width;
  out.set.height = in.height;
  out.set.names = in.names;
  for (const auto plane : in.planes) {
    auto& copy = out.storage.emplace_back(plane.begin(), plane.end());
    for (std::size_t i = 0; i < copy.size(); ++i) {
      if (!valid[i]) copy[i] = fill;
    }
  }
  for (const auto& copy : out.storage) out.set.planes.emplace_back(copy);
  return out;
}

Image makeErrorMaps(const ChannelSet& ref, const ChannelSet& cand, const Mask& valid,
                    const FlipResult* flipResult) {
  Image maps(ref.width, ref.height);
  auto sig = maps.addChannel(errormap::kSigned, kNoData);
  auto abs = maps.addChannel(errormap::kAbs, kNoData);
  const auto channels = static_cast<double>(ref.channelCount());
  for (std::size_t i = 0; i < ref.pixelCount(); ++i) {
    if (!valid[i]) continue;
    double s = 0.0, a = 0.0;
    for (std::size_t c = 0; c < ref.channelCount(); ++c) {
      const double e = static_cast<double>(cand.planes[c][i]) - ref.planes[c][i];
      s += e;
      a += std::abs(e);
    }
    sig[i] = static_cast<float>(s / channels);
    abs[i] = static_cast<float>(a / channels);
  }
  if (flipResult) {
    auto f = maps.addChannel(errormap::kFlip, kNoData);
    for (std::size_t i = 0; i < ref.pixelCount(); ++i) {
      if (valid[i]) f[i] = flipResult->map[i];
    }
  }
  auto& meta = maps.metadata();
  meta["error.reference_channels"] = ref.describe();
  meta["error.candidate_channels"] = cand.describe();
  meta["error.convention"] = "candidate - reference, mean over channels; NaN where not valid";
  return maps;
}

}  // namespace

ComparisonResult compare(const Image& reference, const Image& candidate,
                         const ComparisonConfig& config) {
  validate(config);
  const ChannelSet ref = channelSet(reference, config.referenceChannels);
  const ChannelSet cand =
      channelSet(candidate, config.candidateChannels.empty() ? config.referenceChannels
                                                             : config.candidateChannels);
  requireSameShape(ref, cand);
  std::optional<ChannelSet> stderrs;
  if (!config.referenceStderrChannels.empty()) {
    stderrs = channelSet(reference, config.referenceStderrChannels);
  }
  for (const auto& m : config.masks) requireMaskShape(ref, m);

  ComparisonResult result;
  const Mask valid = validPixels(ref, cand, stderrs ? &*stderrs : nullptr,
                                 config.candidateNonFinite, result.nonFiniteCandidatePixels);
  result.validPixels = valid.count();

  // The maps that pool per mask are computed once over the whole image.
  std::optional<SsimMap> ssim;
  if (config.metrics.ssim && result.validPixels > 0) {
    ssim = ssimMap(ref, cand, valid, SsimSettings{config.peak});
  }
  std::optional<FlipResult> flipResult;
  if (config.metrics.flip && result.validPixels > 0) {
    const FilledSet r = filled(ref, valid, config.flipFill);
    const FilledSet c = filled(cand, valid, config.flipFill);
    flipResult = flip(r.set, c.set, config.flip);
  }

  std::vector<Mask> masks = config.masks;
  if (masks.empty()) masks.push_back(valid);
  for (const Mask& requested : masks) {
    const Mask m = intersect(requested, valid, requested.name());
    ComparisonRow row;
    row.mask = requested.name();
    row.pixels = m.count();
    if (row.pixels > 0) {
      if (config.metrics.errorStats) row.error = errorStats(ref, cand, m, {config.peak});
      if (ssim) row.ssim = maskedMean(ssim->values, m);
      if (flipResult) row.flip = maskedMean(flipResult->map, m);
      if (stderrs) row.noiseAware = noiseAwareMse(ref, cand, *stderrs, m, config.noiseAware);
      if (config.metrics.affineFit) row.affine = affineFit(ref, cand, m);
    }
    result.rows.push_back(std::move(row));
  }
  if (config.errorMaps) {
    result.errorMaps = makeErrorMaps(ref, cand, valid, flipResult ? &*flipResult : nullptr);
  }
  return result;
}

}  // namespace fxt::metrics
