// `fxtruth shade mb` as a user runs it: the result EXR and the per-pass times, an edited shader
// folder that does not compile (file:line, non-zero exit), bad knobs, and no Vulkan driver.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "core/image_io.h"
#include "support/run_binary.h"

namespace fxt::shade_cli_test {
namespace {

using ::testing::HasSubstr;

using testing::runFxtruth;
using Result = testing::CommandResult;

TEST(ShadeCli, WritesTheResultAndPrintsEveryPassTime) {
  testing::TempDir dir;
  const Result r = runFxtruth(
      dir, "shade mb cornell-box --tier dx11 --resolution 96 54 -o " + dir.path().string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  for (const char* pass : {"velocity", "tile-max", "neighbor-max", "reconstruction", "total"}) {
    EXPECT_THAT(r.output, HasSubstr(pass));
  }
  EXPECT_THAT(r.output, HasSubstr("llvmpipe"));
  const Image image = readExr(dir / "cornell-box.mb.dx11.exr");
  EXPECT_EQ(image.width(), 96);
  EXPECT_TRUE(image.hasChannel("color.R"));
  EXPECT_THAT(image.metadata().at("device"), HasSubstr("llvmpipe"));
  EXPECT_THAT(image.metadata().at("settings"), HasSubstr("taps=9"));
  EXPECT_EQ(image.metadata().at("scene"), "cornell-box");
}

TEST(ShadeCli, KnobsOverrideTheTier) {
  testing::TempDir dir;
  const Result r =
      runFxtruth(dir,
                 "shade mb cornell-box --resolution 64 36 --taps 5 --max-radius 0.25 "
                 "--radius-unit height --velocity-encoding unorm8 -o " +
                     dir.path().string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const Image image = readExr(dir / "cornell-box.mb.current-gen-custom.exr");
  EXPECT_THAT(image.metadata().at("settings"),
              HasSubstr("taps=5 max_radius=0.25 tile_size=auto radius_unit=height"));
  EXPECT_THAT(image.metadata().at("settings"), HasSubstr("velocity_encoding=unorm8"));
}

// A copy of shaders/ with a syntax error on a known line: the run names that file and line.
TEST(ShadeCli, ABrokenShaderFailsWithFileAndLine) {
  testing::TempDir dir;
  const auto copy = dir / "shaders";
  std::filesystem::copy(testing::sourceDir() / "shaders", copy,
                        std::filesystem::copy_options::recursive);
  const auto broken = copy / "motionblur" / "reconstruct.comp";
  std::ifstream in(broken);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  in.close();
  const auto main = std::find_if(lines.begin(), lines.end(), [](const std::string& l) {
    return l.rfind("void main()", 0) == 0;
  });
  ASSERT_NE(main, lines.end());
  const auto brokenLine = static_cast<int>(main - lines.begin()) + 2;  // the line after main's
  lines.insert(main + 1, "  float oops = ;");
  std::ofstream out(broken, std::ios::trunc);
  for (const auto& l : lines) out << l << "\n";
  out.close();

  const Result r =
      runFxtruth(dir, "--shaders " + copy.string() +
                          " shade mb cornell-box --resolution 32 18 -o " + dir.path().string());
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr(std::filesystem::canonical(broken).string() + ":" +
                                  std::to_string(brokenLine) + ": error:"))
      << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "cornell-box.mb.current-gen.exr"));
}

TEST(ShadeCli, BadKnobsAndDevicesAreErrorsNotCrashes) {
  testing::TempDir dir;
  const std::string out = " -o " + dir.path().string();
  Result r = runFxtruth(dir, "shade mb cornell-box --resolution 32 18 --taps 8" + out);
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("taps: 8 must be odd"));
  r = runFxtruth(dir, "shade mb cornell-box --resolution 32 18 --jitter blue" + out);
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("none, checkerboard, random-4x4"));
  r = runFxtruth(dir, "--device no-such-gpu shade mb cornell-box --resolution 32 18" + out);
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("[0] llvmpipe"));
  r = runFxtruth(dir, "--shaders " + (dir / "nope").string() + " shade mb cornell-box" + out);
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("not a folder"));
}

// With no Vulkan driver the loader finds nothing: the error says what to install.
TEST(ShadeCli, NoVulkanDriverNamesThePackage) {
  testing::TempDir dir;
  const std::string noDriver =
      "VK_DRIVER_FILES=/nonexistent.json VK_ICD_FILENAMES=/nonexistent.json";
  const Result r = runFxtruth(
      dir, "shade mb cornell-box --resolution 32 18 -o " + dir.path().string(), noDriver);
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("mesa-vulkan-drivers")) << r.output;
}

}  // namespace
}  // namespace fxt::shade_cli_test
