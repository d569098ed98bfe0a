#include "groundtruth/ao_truth.h"

#include <optional>

#include "core/content_hash.h"
#include "core/memory_estimate.h"
#include "groundtruth/gbuffer.h"
#include "groundtruth/heightfield_ao.h"
#include "scenes/scene_hash.h"

namespace fxt {

std::string aoTruthKey(const Scene& scene, const AoSettings& s, std::size_t radiusIndex,
                       AoReference reference) {
  return aoTruthKeyOf(sceneContentHash(scene), s, radiusIndex, reference);
}

std::string aoTruthKeyOf(const std::string& sceneHash, const AoSettings& s, std::size_t radiusIndex,
                         AoReference reference) {
  ContentHash h;
  h.text(reference == AoReference::RayTraced ? "ao" : "ao-heightfield").text(kGroundTruthVersion);
  if (reference == AoReference::HeightField) h.text(kHeightFieldVersion);
  h.text(sceneHash);
  h.values(s.radii).value(radiusIndex);
  h.value(static_cast<int>(s.weighting)).value(static_cast<int>(s.sampler));
  h.value(s.replicates).value(s.minSamples).value(s.maxSamples).value(s.targetStderr).value(s.seed);
  return h.hex();
}

AoTruth computeAoTruth(const RayScene& rays, const AoSettings& settings, AoReference reference,
                       const GroundTruthCache* cache, const Image* gbuffer) {
  requireMemory(aoTruthMemory(rays.scene().resolution, settings.radii.size(), settings.maxSamples,
                              reference == AoReference::HeightField));  // refused up front
  const Scene& scene = rays.scene();
  AoTruth truth;
  const std::string sceneHash = cache ? rays.contentHash() : std::string();
  if (cache) {
    std::vector<Image> loaded;
    for (std::size_t j = 0; j < settings.radii.size(); ++j) {
      auto image = cache->load(aoTruthKeyOf(sceneHash, settings, j, reference));
      if (!image) break;
      loaded.push_back(std::move(*image));
    }
    if (loaded.size() == settings.radii.size()) {
      truth.result.images = std::move(loaded);
      truth.fromCache = true;
      return truth;
    }
  }
  std::optional<Image> rendered;
  if (!gbuffer) gbuffer = &rendered.emplace(renderGBuffer(rays));
  if (reference == AoReference::RayTraced) {
    truth.result = AmbientOcclusionIntegrator(rays, settings).render(*gbuffer);
  } else {
    truth.result = HeightFieldAo(*gbuffer, scene, settings).render();
  }
  if (cache) {
    for (std::size_t j = 0; j < settings.radii.size(); ++j) {
      cache->store(aoTruthKeyOf(sceneHash, settings, j, reference), truth.result.images[j]);
    }
  }
  return truth;
}

}  // namespace fxt
