// Row keys see every input of a stored row: each field of the effect settings, of the versions,
// the truth keys and the timing repeats, changed one at a time, gives a key of its own. The
// structs are taken apart with structured bindings, so a field added to AoEffectSettings,
// MotionBlurSettings or Versions stops this file compiling until it is keyed and varied here.
// And the shader folder's hash follows one byte and one name.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "pipeline/row_keys.h"
#include "pipeline/versions.h"
#include "support/temp_dir.h"

namespace fxt::key_coverage_test {
namespace {

Versions someVersions() {
  Versions v;
  v.fxtruth = "1.0";
  v.embree = "3.13.5";
  v.glslang = "11.13.0";
  v.device = "llvmpipe (LLVM 15.0.6, 256 bits) Mesa 22.3.6";
  v.shadersHash = "0123456789abcdef";
  return v;
}

template <typename Settings>
using Changes = std::vector<std::pair<const char*, std::function<void(Settings&)>>>;

TEST(RowKeys, EveryAoSettingChangesTheRowKey) {
  const AoEffectSettings base = kAoCurrentGen;
  // Adding a field to AoEffectSettings breaks this binding: key it (the AO knob table) and add
  // a change below.
  [[maybe_unused]] const auto& [name, taps, mirroredTaps, radius, pixelClamp, bias, intensity, spiralTurns,
                                randomRotation, mipLevels, mipOffsetLog2, falloff, normalSource, blurRadius,
                                blurDepthSensitivity, depthFormat, reversedZ, normalEncoding] = base;
  constexpr std::size_t kFields = 18;
  const Changes<AoEffectSettings> changes = {
      {"taps", [](auto& s) { s.taps += 2; }},
      {"mirrored taps", [](auto& s) { s.mirroredTaps = !s.mirroredTaps; }},
      {"radius", [](auto& s) { s.radius = std::nextafter(s.radius, 2.0 * s.radius); }},
      {"pixel clamp", [](auto& s) { s.pixelClamp = s.pixelClamp ? *s.pixelClamp + 1.0 : 64.0; }},
      {"pixel clamp unset", [](auto& s) { s.pixelClamp = s.pixelClamp ? std::nullopt : std::optional<double>(32.0); }},
      {"bias", [](auto& s) { s.bias = s.bias ? *s.bias + 0.01 : 0.02; }},
      {"intensity", [](auto& s) { s.intensity *= 1.5; }},
      {"spiral turns", [](auto& s) { s.spiralTurns = s.spiralTurns ? *s.spiralTurns + 1.0 : 3.0; }},
      {"random rotation", [](auto& s) { s.randomRotation = !s.randomRotation; }},
      {"mip levels", [](auto& s) { s.mipLevels = s.mipLevels == 1 ? 4 : 1; }},
      {"mip offset", [](auto& s) { s.mipOffsetLog2 += 1; }},
      {"falloff", [](auto& s) { s.falloff = s.falloff == AoFalloff::Sao ? AoFalloff::Alchemy : AoFalloff::Sao; }},
      {"normal source", [](auto& s) { s.normalSource = s.normalSource == NormalSource::Depth ? NormalSource::GBuffer : NormalSource::Depth; }},
      {"blur radius", [](auto& s) { s.blurRadius += 1; }},
      {"blur depth sensitivity", [](auto& s) { s.blurDepthSensitivity *= 2.0; }},
      {"depth format", [](auto& s) { s.depthFormat = s.depthFormat == DepthFormat::D24 ? DepthFormat::D32F : DepthFormat::D24; }},
      {"reversed z", [](auto& s) { s.reversedZ = !s.reversedZ; }},
      {"normal encoding", [](auto& s) { s.normalEncoding = s.normalEncoding == NormalEncoding::Oct8 ? NormalEncoding::Float : NormalEncoding::Oct8; }},
  };
  // Every field but the name (a label: the tier's knobs are the settings) has a change; the
  // pixel clamp has two (a value, and set vs unset).
  EXPECT_EQ(changes.size(), kFields - 1 + 1);
  const Versions v = someVersions();
  std::set<std::string> keys{aoRowKey("truth", "heightfield", base, 3, v)};
  EXPECT_EQ(*keys.begin(), aoRowKey("truth", "heightfield", base, 3, v));
  for (const auto& [what, change] : changes) {
    AoEffectSettings s = base;
    change(s);
    EXPECT_TRUE(keys.insert(aoRowKey("truth", "heightfield", s, 3, v)).second) << what;
  }
}

TEST(RowKeys, EveryMotionBlurSettingChangesTheRowKey) {
  const MotionBlurSettings base = kMotionBlurCurrentGen;
  // Adding a field to MotionBlurSettings breaks this binding: key it (the motion-blur knob
  // table) and add a change below.
  [[maybe_unused]] const auto& [name, taps, maxRadius, tileSize, jitter, softDepthExtent, centerWeight,
                                velocityEncoding, branchOnVelocity, alternateVelocities] = base;
  constexpr std::size_t kFields = 10;
  const Changes<MotionBlurSettings> changes = {
      {"taps", [](auto& s) { s.taps += 2; }},
      {"max radius", [](auto& s) { s.maxRadius.value = std::nextafter(s.maxRadius.value, 100.0); }},
      {"max radius unit", [](auto& s) {
         s.maxRadius.unit = s.maxRadius.unit == ScreenUnit::Pixels ? ScreenUnit::ImageHeight : ScreenUnit::Pixels;
       }},
      {"tile size", [](auto& s) { s.tileSize = ScreenLength{s.tileSize ? s.tileSize->value + 1.0 : 4.0}; }},
      {"jitter", [](auto& s) { s.jitter = s.jitter == JitterPattern::None ? JitterPattern::Random4x4 : JitterPattern::None; }},
      {"soft depth extent", [](auto& s) { s.softDepthExtent *= 2.0; }},
      {"center weight", [](auto& s) { s.centerWeight *= 2.0; }},
      {"velocity encoding", [](auto& s) {
         s.velocityEncoding = s.velocityEncoding == VelocityEncoding::Unorm8 ? VelocityEncoding::Float : VelocityEncoding::Unorm8;
       }},
      {"branch on velocity", [](auto& s) { s.branchOnVelocity = !s.branchOnVelocity; }},
      {"alternate velocities", [](auto& s) { s.alternateVelocities = !s.alternateVelocities; }},
  };
  // Every field but the name has a change; the max radius has two (its value and its unit).
  EXPECT_EQ(changes.size(), kFields - 1 + 1);
  const Versions v = someVersions();
  std::set<std::string> keys{motionBlurRowKey("truth", base, 3, v)};
  for (const auto& [what, change] : changes) {
    MotionBlurSettings s = base;
    change(s);
    EXPECT_TRUE(keys.insert(motionBlurRowKey("truth", s, 3, v)).second) << what;
  }
}

TEST(RowKeys, EveryVersionTheTruthAndTheTimingRepeatsChangeBothRowKeys) {
  const Versions base = someVersions();
  // Adding a field to Versions breaks this binding: hash it in row_keys.cpp and vary it here.
  [[maybe_unused]] const auto& [fxtruth, embree, glslang, device, shadersHash] = base;
  const Changes<Versions> changes = {
      {"fxtruth", [](auto& v) { v.fxtruth += "+1"; }},
      {"embree", [](auto& v) { v.embree = "4.0.0"; }},
      {"glslang", [](auto& v) { v.glslang = "12.0.0"; }},
      {"device", [](auto& v) { v.device = "llvmpipe (LLVM 15.0.6, 128 bits) Mesa 22.3.6"; }},
      {"shaders", [](auto& v) { v.shadersHash = "0123456789abcdee"; }},
  };
  EXPECT_EQ(changes.size(), 5u);
  const AoEffectSettings ao = kAoCurrentGen;
  const MotionBlurSettings mb = kMotionBlurCurrentGen;
  std::set<std::string> aoKeys{aoRowKey("truth", "hf", ao, 3, base)};
  std::set<std::string> mbKeys{motionBlurRowKey("truth", mb, 3, base)};
  for (const auto& [what, change] : changes) {
    Versions v = base;
    change(v);
    EXPECT_TRUE(aoKeys.insert(aoRowKey("truth", "hf", ao, 3, v)).second) << what;
    EXPECT_TRUE(mbKeys.insert(motionBlurRowKey("truth", mb, 3, v)).second) << what;
  }
  EXPECT_TRUE(aoKeys.insert(aoRowKey("truth2", "hf", ao, 3, base)).second) << "AO truth";
  EXPECT_TRUE(aoKeys.insert(aoRowKey("truth", "hf2", ao, 3, base)).second) << "height-field truth";
  EXPECT_TRUE(aoKeys.insert(aoRowKey("truth", "", ao, 3, base)).second) << "no height-field truth";
  EXPECT_TRUE(aoKeys.insert(aoRowKey("truth", "hf", ao, 5, base)).second) << "AO timing repeats";
  EXPECT_TRUE(mbKeys.insert(motionBlurRowKey("truth2", mb, 3, base)).second) << "motion-blur truth";
  EXPECT_TRUE(mbKeys.insert(motionBlurRowKey("truth", mb, 5, base)).second) << "motion-blur timing repeats";
  // The two effects never share a key.
  for (const auto& k : mbKeys) EXPECT_FALSE(aoKeys.count(k));
}

TEST(RowKeys, TheShaderHashFollowsEveryByteAndEveryName) {
  testing::TempDir dir;
  namespace fs = std::filesystem;
  auto write = [](const fs::path& p, const std::string& text) {
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
  };
  const fs::path a = dir.path() / "a", b = dir.path() / "b";
  write(a / "ao" / "gather.comp", "void main() { x = 1; }\n");
  write(a / "motionblur" / "reconstruct.comp", "void main() { y = 2; }\n");
  write(b / "ao" / "gather.comp", "void main() { x = 1; }\n");
  write(b / "motionblur" / "reconstruct.comp", "void main() { y = 2; }\n");
  const std::string hash = folderHash(a);
  EXPECT_EQ(hash, folderHash(b)) << "the same files in another folder";
  write(b / "motionblur" / "reconstruct.comp", "void main() { y = 3; }\n");
  const std::string edited = folderHash(b);
  EXPECT_NE(hash, edited) << "one byte";
  write(b / "motionblur" / "reconstruct.comp", "void main() { y = 2; }\n");
  EXPECT_EQ(hash, folderHash(b)) << "the byte put back";
  fs::rename(b / "motionblur" / "reconstruct.comp", b / "motionblur" / "reconstruct2.comp");
  EXPECT_NE(hash, folderHash(b)) << "a renamed file";
  fs::rename(b / "motionblur" / "reconstruct2.comp", b / "motionblur" / "reconstruct.comp");
  fs::rename(b / "ao" / "gather.comp", b / "motionblur" / "gather.comp");
  EXPECT_NE(hash, folderHash(b)) << "a file moved between folders";
}

}  // namespace
}  // namespace fxt::key_coverage_test
