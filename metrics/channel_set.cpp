#include "metrics/channel_set.h"

#include <cmath>

#include "core/error.h"
#include "metrics/mask.h"

namespace fxt::metrics {

std::string ChannelSet::describe() const {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

ChannelSet channelSet(const Image& image, const std::vector<std::string>& channels) {
  if (channels.empty()) throw makeError("no channels named for the comparison");
  ChannelSet set;
  set.width = image.width();
  set.height = image.height();
  for (const auto& name : channels) {
    set.names.push_back(name);
    set.planes.push_back(image.channel(name));  // throws, naming what exists
  }
  return set;
}

void requireSameShape(const ChannelSet& reference, const ChannelSet& candidate,
                      std::string_view referenceRole, std::string_view candidateRole) {
  if (reference.width != candidate.width || reference.height != candidate.height ||
      reference.channelCount() != candidate.channelCount()) {
    throw makeError("{} {}x{} ({}) vs {} {}x{} ({}): sizes and channel counts must match",
                    referenceRole, reference.width, reference.height, reference.describe(),
                    candidateRole, candidate.width, candidate.height, candidate.describe());
  }
}

void requireMaskShape(const ChannelSet& set, const Mask& mask) {
  if (mask.width() != set.width || mask.height() != set.height) {
    throw makeError("mask '{}' is {}x{} but the images ({}) are {}x{}", mask.name(), mask.width(),
                    mask.height(), set.describe(), set.width, set.height);
  }
}

void requireFiniteInside(const ChannelSet& set, const Mask& mask, std::string_view role) {
  requireMaskShape(set, mask);
  for (std::size_t c = 0; c < set.channelCount(); ++c) {
    const auto plane = set.planes[c];
    for (std::size_t i = 0; i < plane.size(); ++i) {
      if (mask[i] && !std::isfinite(plane[i])) {
        const auto w = static_cast<std::size_t>(set.width);
        throw makeError("{} channel '{}' is {} at pixel ({}, {}) inside mask '{}'", role,
                        set.names[c], plane[i], i % w, i / w, mask.name());
      }
    }
  }
}

}  // namespace fxt::metrics
