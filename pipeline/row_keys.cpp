#include "pipeline/row_keys.h"

#include "core/content_hash.h"
#include "effects/ao/ao_knob_table.h"
#include "effects/motionblur/motion_blur_knob_table.h"

namespace fxt {

namespace {

// Bumped whenever the comparison (masks, metrics, columns) changes what a stored row says.
constexpr const char* kRowVersion = "rows-3";

void hashVersions(ContentHash& h, const Versions& v) {
  h.text(v.fxtruth).text(v.embree).text(v.glslang).text(v.device).text(v.shadersHash);
}

}  // namespace

std::string aoRowKey(const std::string& truthKey, const std::string& heightFieldKey,
                     const AoEffectSettings& settings, int timingRepeats, const Versions& versions) {
  ContentHash h;
  h.text(kRowVersion).text("ao").text(truthKey).text(heightFieldKey);
  aoKnobTable().hash(h, settings);
  h.value(timingRepeats);
  hashVersions(h, versions);
  return h.hex();
}

std::string motionBlurRowKey(const std::string& truthKey, const MotionBlurSettings& settings,
                             int timingRepeats, const Versions& versions) {
  ContentHash h;
  h.text(kRowVersion).text("motion_blur").text(truthKey);
  motionBlurKnobTable().hash(h, settings);
  h.value(timingRepeats);
  hashVersions(h, versions);
  return h.hex();
}

}  // namespace fxt
