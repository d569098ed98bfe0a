// `fxtruth shade ao` as a user runs it: the visibility EXR and the per-pass times, knobs over a
// tier (the emulated formats included), and bad knobs or inputs as errors naming the value.
#include <gmock/gmock.h>
#include <gtest/gtest.h>


#include "core/image_io.h"
#include "support/run_binary.h"

namespace fxt::ao_shade_cli_test {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

using testing::runFxtruth;
using Result = testing::CommandResult;

TEST(ShadeAoCli, WritesVisibilityAndPrintsEveryPassTime) {
  testing::TempDir dir;
  const Result r = runFxtruth(
      dir, "shade ao cornell-box --tier dx11 --resolution 96 54 --runs 2 -o " + dir.path().string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  for (const char* pass : {"camera-space-z", "normals", "depth-mips", "gather", "blur-h", "blur-v", "total"}) {
    EXPECT_THAT(r.output, HasSubstr(pass));
  }
  const Image image = readExr(dir / "cornell-box.ao.dx11.exr");
  EXPECT_EQ(image.width(), 96);
  const auto v = image.channel("ao.V");
  const auto mask = image.channel("ao.mask");
  std::size_t occluded = 0, sky = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    ASSERT_TRUE(v[i] >= 0.0f && v[i] <= 1.0f);
    occluded += v[i] < 0.999f;
    sky += mask[i] == 0.0f;
  }
  EXPECT_GT(occluded, 20u) << "the box's creases darken";
  EXPECT_GT(sky, 0u) << "the box stands in front of sky";
  EXPECT_THAT(image.metadata().at("settings"), HasSubstr("taps=9"));
  EXPECT_THAT(image.metadata().at("device"), HasSubstr("llvmpipe"));
  EXPECT_TRUE(image.metadata().contains("time_ns.gather"));
  EXPECT_EQ(image.metadata().at("scene"), "cornell-box");
}

TEST(ShadeAoCli, KnobsOverrideTheTier) {
  testing::TempDir dir;
  const Result r = runFxtruth(
      dir, "shade ao cornell-box --resolution 64 36 --taps 16 --radius 0.3 --pixel-clamp none "
           "--falloff sao --normals depth --depth-format d24 --reversed-z true --blur-radius 0 "
           "--runs 1 -o " + dir.path().string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_THAT(r.output, Not(HasSubstr("blur-h")));
  const Image image = readExr(dir / "cornell-box.ao.current-gen-custom.exr");
  const auto& settings = image.metadata().at("settings");
  EXPECT_THAT(settings, HasSubstr("taps=16 mirrored_taps=true radius=0.3 pixel_clamp=none"));
  EXPECT_THAT(settings, HasSubstr("falloff=sao normals=depth blur_radius=0"));
  EXPECT_THAT(settings, HasSubstr("depth_format=d24 reversed_z=true"));
}

TEST(ShadeAoCli, BadKnobsAndInputsAreErrorsNotCrashes) {
  testing::TempDir dir;
  const std::string out = " --resolution 32 18 -o " + dir.path().string();
  Result r = runFxtruth(dir, "shade ao cornell-box --taps 5" + out);
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("taps: 5 must be even with mirrored_taps"));
  r = runFxtruth(dir, "shade ao cornell-box --falloff hbao" + out);
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("seed, alchemy, sao"));
  r = runFxtruth(dir, "shade ao cornell-box --reversed-z true" + out);
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("reversed_z needs a device depth_format"));
  r = runFxtruth(dir, "shade ao cornell-box --radius -1" + out);
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("radius: -1"));
  r = runFxtruth(dir, "shade ao gbuffer.exr -o " + dir.path().string());
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("does not record the camera's orientation"));
}

}  // namespace
}  // namespace fxt::ao_shade_cli_test
