#include "scenes/scene_hash.h"

#include "core/content_hash.h"

namespace fxt {

namespace {

template <typename T>
void hashKeys(ContentHash& h, const Keyframes<T>& k) {
  h.values(k.times).values(k.values).value(static_cast<int>(k.interpolation));
}

}  // namespace

std::string sceneContentHash(const Scene& scene) {
  ContentHash h;
  h.text("fxtruth-scene-v1");
  h.value(scene.resolution).value(scene.framesPerSecond);
  h.value(scene.camera.fovYDegrees).value(scene.camera.nearPlane).value(scene.camera.farPlane);
  h.value(scene.camera.node);
  h.value(scene.shutter.center).value(scene.shutter.exposure);
  h.value(scene.lighting.ambient).value(scene.lighting.toLight).value(scene.lighting.strength);
  h.value(scene.background);
  h.value(scene.nodes.size());
  for (const auto& n : scene.nodes) {
    const auto& t = n.track;
    h.value(n.parent).value(t.rest.translation).value(t.rest.rotation).value(t.rest.scale);
    h.value(t.referenceTime).value(t.linearVelocity).value(t.angularVelocity);
    hashKeys(h, t.translationKeys);
    hashKeys(h, t.rotationKeys);
    hashKeys(h, t.scaleKeys);
  }
  h.value(scene.meshes.size());
  for (const auto& m : scene.meshes) h.values(m.positions).values(m.uvs).values(m.triangles).value(m.material);
  h.value(scene.materials.size());
  for (const auto& m : scene.materials) h.value(m.baseColorFactor).value(m.baseColorTexture);
  h.value(scene.textures.size());
  for (const auto& t : scene.textures) h.value(t.width).value(t.height).values(t.texels);
  h.value(scene.instances.size());
  for (const auto& i : scene.instances) h.value(i.mesh).value(i.node);
  return h.hex();
}

}  // namespace fxt
