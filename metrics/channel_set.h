// ChannelSet: the named channels of one image that a metric reads, as equal-size float planes.
// Every metric here takes (reference, candidate) channel sets, reference first.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/image.h"

namespace fxt::metrics {

class Mask;

struct ChannelSet {
  int width = 0;
  int height = 0;
  std::vector<std::string> names;              // one per plane, for messages
  std::vector<std::span<const float>> planes;  // each width * height values, row 0 on top

  [[nodiscard]] std::size_t pixelCount() const {
    return static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  }
  [[nodiscard]] std::size_t channelCount() const { return planes.size(); }
  // "ao.V" or "color.R, color.G, color.B".
  [[nodiscard]] std::string describe() const;
};

// Views `channels` of `image` (which must outlive the set). Throws fxt::Error for an empty
// list or a missing channel (naming it and the channels that exist).
ChannelSet channelSet(const Image& image, const std::vector<std::string>& channels);

// Throws fxt::Error unless both sets have the same size and channel count; the message names
// both sides ("reference 64x48 (ao.V) vs candidate 32x24 (ao.V)").
void requireSameShape(const ChannelSet& reference, const ChannelSet& candidate,
                      std::string_view referenceRole = "reference",
                      std::string_view candidateRole = "candidate");

// Throws fxt::Error unless `mask` has the set's size, naming the mask and both sizes.
void requireMaskShape(const ChannelSet& set, const Mask& mask);

// Throws fxt::Error naming the role, channel and pixel of the first non-finite value inside
// `mask`: the metrics never turn a NaN into a number silently.
void requireFiniteInside(const ChannelSet& set, const Mask& mask, std::string_view role);

}  // namespace fxt::metrics
