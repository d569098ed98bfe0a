#include "metrics/ao_decomposition.h"

namespace fxt::metrics {

AoDecomposition decomposeAoError(const ChannelSet& truth, const ChannelSet& heightField,
                                 const ChannelSet& shader, const Mask& mask,
                                 const ErrorStatsSettings& settings) {
  requireSameShape(truth, heightField, "truth", "height field");
  requireSameShape(truth, shader, "truth", "shader");
  AoDecomposition d;
  d.screenLimit = errorStats(truth, heightField, mask, settings);  // checks finiteness, emptiness
  d.shaderError = errorStats(heightField, shader, mask, settings);
  d.total = errorStats(truth, shader, mask, settings);
  double cross = 0.0;
  for (std::size_t c = 0; c < truth.channelCount(); ++c) {
    for (std::size_t i = 0; i < truth.pixelCount(); ++i) {
      if (!mask[i]) continue;
      const double t = truth.planes[c][i], h = heightField.planes[c][i], s = shader.planes[c][i];
      cross += (h - t) * (s - h);
    }
  }
  d.crossTerm = cross / static_cast<double>(d.total.samples);
  return d;
}

}  // namespace fxt::metrics
