#include "groundtruth/mb_truth.h"

#include <algorithm>

#include "core/content_hash.h"
#include "core/error.h"
#include "core/memory_estimate.h"
#include "scenes/scene_hash.h"

namespace fxt {

namespace {

// The sharp frame's color as a ground-truth image: what integrating a still shutter would
// converge to, given exactly and with no error.
Image sharpFrameAsTruth(const Image& sharp, const Scene& scene) {
  Image image(sharp.width(), sharp.height());
  for (int c = 0; c < 3; ++c) {
    auto src = sharp.channel(gbuffer::kColor[c]);
    auto dst = image.addChannel(mbchannel::kColor[c]);
    std::copy(src.begin(), src.end(), dst.begin());
  }
  image.addChannel(mbchannel::kStderr, 0.0f);
  for (int c = 0; c < 3; ++c) image.addChannel(mbchannel::kStderrChannel[c], 0.0f);
  image.addChannel(mbchannel::kSamples, 1.0f);
  auto& meta = image.metadata();
  meta = sharp.metadata();
  meta["kind"] = "mb";
  meta["mb.source"] = scene.shutter.exposure > 0.0 ? "sharp frame (no motion over the shutter)"
                                                   : "sharp frame (exposure 0)";
  return image;
}

}  // namespace

std::string mbTruthKey(const Scene& scene, const MbSettings& s) { return mbTruthKeyOf(sceneContentHash(scene), s); }

std::string mbTruthKeyOf(const std::string& sceneHash, const MbSettings& s) {
  ContentHash h;
  h.text("mb").text(kGroundTruthVersion).text(kMbTruthVersion);
  h.text(sceneHash);
  h.value(static_cast<int>(s.sampler));
  h.value(s.replicates).value(s.minSamples).value(s.maxSamples).value(s.targetStderr).value(s.seed);
  return h.hex();
}

bool mbTruthIsSharpFrame(const Scene& scene) { return !scene.hasMotion(); }

MbTruth computeMbTruth(const RayScene& rays, const MbSettings& settings, const GroundTruthCache* cache) {
  requireMemory(mbTruthMemory(rays.scene().resolution, settings.maxSamples, rays.scene().hasMotion()));
  const Scene& scene = rays.scene();
  FXT_CHECK_MSG(!settings.exposure || *settings.exposure == scene.shutter.exposure,
                "the RayScene's exposure {} is not the settings' {}: build it from withMbShutter()",
                scene.shutter.exposure, *settings.exposure);
  MbTruth truth;
  truth.sharp = renderGBuffer(rays, &truth.sharpStats);
  if (mbTruthIsSharpFrame(scene)) {
    truth.sharpFrame = true;
    truth.blurred = sharpFrameAsTruth(truth.sharp, scene);
    return truth;
  }
  const std::string key = mbTruthKeyOf(rays.contentHash(), settings);
  if (cache) {
    if (auto image = cache->load(key)) {
      truth.blurred = std::move(*image);
      truth.fromCache = true;
      return truth;
    }
  }
  MbResult result = MotionBlurIntegrator(rays, settings).render();
  truth.blurred = std::move(result.image);
  truth.stats = result.stats;
  if (cache) cache->store(key, truth.blurred);
  return truth;
}

}  // namespace fxt
