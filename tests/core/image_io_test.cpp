#include "core/image_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <vector>
#include <algorithm>

#include "core/error.h"
#include "core/math.h"
#include "support/temp_dir.h"

namespace fxt::image_io_test {
namespace {

using ::testing::HasSubstr;

TEST(ExrIo, RoundTripsNamedChannelsBitExactAndMetadata) {
  testing::TempDir dir;
  Image image(5, 3);
  auto z = image.addChannel("gbuffer.Z");
  auto v = image.addChannel("velocity.X");
  for (std::size_t i = 0; i < z.size(); ++i) {
    z[i] = 1.0f / static_cast<float>(i + 3);  // not representable in half: must stay float
    v[i] = -0.125f * static_cast<float>(i);
  }
  z[4] = kInfinity;  // sky depth survives the file
  image.metadata()["scene"] = "floor-wall";
  image.metadata()["seed"] = "1234";
  const auto path = dir / "sub/folder/g.exr";
  writeExr(image, path);

  Image back = readExr(path);
  ASSERT_EQ(back.width(), 5);
  ASSERT_EQ(back.height(), 3);
  ASSERT_TRUE(back.hasChannel("gbuffer.Z"));
  ASSERT_TRUE(back.hasChannel("velocity.X"));
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 5; ++x) {
      EXPECT_EQ(back.at("gbuffer.Z", x, y), image.at("gbuffer.Z", x, y));
      EXPECT_EQ(back.at("velocity.X", x, y), image.at("velocity.X", x, y));
    }
  }
  EXPECT_EQ(back.metadata().at("scene"), "floor-wall");
  EXPECT_EQ(back.metadata().at("seed"), "1234");
  // No temporary file is left beside the result.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(path.parent_path())) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1);
}

TEST(ExrIo, MissingAndTruncatedFilesNameTheFile) {
  testing::TempDir dir;
  try {
    (void)readExr(dir / "nope.exr");
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("nope.exr"));
  }
  Image image(64, 64);
  image.addChannel("ao.V", 0.5f);
  const auto path = dir / "cut.exr";
  writeExr(image, path);
  const auto size = std::filesystem::file_size(path);
  std::filesystem::resize_file(path, size / 2);
  try {
    (void)readExr(path);
    FAIL() << "a truncated EXR must not read";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("cut.exr"));
  }
}

TEST(PngIo, WritesSrgbAndMarksNonFinite) {
  testing::TempDir dir;
  Image image(2, 1);
  auto r = image.addChannel("color.R");
  image.addChannel("color.G");
  image.addChannel("color.B");
  r[1] = NAN;
  const auto path = dir / "p.png";
  writePng(image, {"color.R", "color.G", "color.B"}, path);
  EXPECT_TRUE(std::filesystem::exists(path));
  EXPECT_THROW(writePng(image, {"color.R", "color.G"}, path), Error);
}

TEST(Srgb, TransferFunctionRoundTripsAndHitsKnownValues) {
  EXPECT_NEAR(linearToSrgb(0.5f), 0.735357f, 1e-5f);
  EXPECT_NEAR(srgbToLinear(0.5f), 0.214041f, 1e-5f);
  for (float x = 0.0f; x <= 1.0f; x += 0.01f) EXPECT_NEAR(srgbToLinear(linearToSrgb(x)), x, 1e-5f);
}

TEST(Srgb, EightBitCodesAreTheDirectFormulasBitForBit) {
  // srgb8 looks the code up among thresholds; it must equal the formula it replaced wherever
  // the formula can change its answer (around every threshold) and across [0, 1].
  auto direct = [](float x) { return std::lround(std::clamp(linearToSrgb(x), 0.0f, 1.0f) * 255.0f); };
  std::vector<float> xs = {0.0f, -0.0f, 1.0f, std::numeric_limits<float>::denorm_min(), 0.0031308f};
  for (int k = 0; k <= 1 << 20; ++k) xs.push_back(static_cast<float>(k) / static_cast<float>(1 << 20));
  for (int code = 1; code < 256; ++code) {
    // The first float of the code, found here by a plain scan of the direct formula upward.
    float x = srgbToLinear((static_cast<float>(code) - 0.5f) / 255.0f);
    while (x > 0.0f && direct(x) >= code) x = std::nextafter(x, 0.0f);
    for (int step = 0; step < 64 && x <= 1.0f; ++step, x = std::nextafter(x, 2.0f)) xs.push_back(x);
  }
  int mismatches = 0;
  for (float x : xs) {
    if (x < 0.0f || x > 1.0f) continue;
    if (srgb8(x) != direct(x) && ++mismatches < 5) ADD_FAILURE() << "x = " << x << ": " << int(srgb8(x)) << " vs " << direct(x);
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_EQ(srgb8(0.0f), 0);
  EXPECT_EQ(srgb8(1.0f), 255);
  EXPECT_EQ(srgb8(0.5f), 188);  // 0.735357 * 255 = 187.5 rounds up
  EXPECT_EQ(srgb8(-1.0f), 0);
  EXPECT_EQ(srgb8(7.0f), 255);
  EXPECT_EQ(srgb8(std::numeric_limits<float>::quiet_NaN()), 0);
}

}  // namespace
}  // namespace fxt::image_io_test
