// End-to-end: the fxtruth binary as a user runs it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/image_io.h"
#include "support/run_binary.h"

namespace fxt::cli_test {
namespace {

using ::testing::HasSubstr;

using testing::runFxtruth;

TEST(Cli, HelpOnEveryVerb) {
  testing::TempDir dir;
  for (const char* verb : {"", "scenes", "gbuffer", "truth ao", "truth mb", "shade mb", "shade ao",
                           "sweep", "run", "gate", "report", "baseline create", "baseline update",
                           "baseline approve"}) {
    const auto r = runFxtruth(dir, std::string(verb) + " --help");
    EXPECT_EQ(r.exitCode, 0) << verb << "\n" << r.output;
    EXPECT_THAT(r.output, HasSubstr("Usage")) << verb;
  }
}

TEST(Cli, ScenesListsTheLibraryWithEffects) {
  testing::TempDir dir;
  const auto r = runFxtruth(dir, "scenes");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  for (const char* name : {"floor-wall", "cornell-box", "suzanne", "boombox", "hard-cases"}) {
    EXPECT_THAT(r.output, HasSubstr(name));
  }
  EXPECT_THAT(r.output, HasSubstr("ao,motion_blur"));
  // And the stress families, each with its parameters and their ranges.
  for (const char* family : {"stress-slab", "stress-coplanar", "stress-grazing", "stress-velocity"}) {
    EXPECT_THAT(r.output, HasSubstr(family));
  }
  EXPECT_THAT(r.output, HasSubstr("gap_m            [0, 10], default 0.01"));
}

TEST(Cli, GBufferWritesTheExrWithEveryChannel) {
  testing::TempDir dir;
  const auto r = runFxtruth(dir, "-q gbuffer floor-wall cornell-box --resolution 48 27 --png -o " +
                              dir.path().string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const Image g = readExr(dir / "cornell-box.gbuffer.exr");
  EXPECT_EQ(g.width(), 48);
  EXPECT_EQ(g.height(), 27);
  for (const char* c : {"color.R", "gbuffer.Z", "normal.Y", "position.X", "id.object",
                        "id.primitive", "velocity.X", "velocity.Y"}) {
    EXPECT_TRUE(g.hasChannel(c)) << c;
  }
  EXPECT_EQ(g.metadata().at("scene"), "cornell-box");
  EXPECT_TRUE(std::filesystem::exists(dir / "floor-wall.color.png"));
}

TEST(Cli, BadInputFailsWithAMessageNotACrash) {
  testing::TempDir dir;
  auto r = runFxtruth(dir, "gbuffer no-such-scene -o " + dir.path().string());
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("'no-such-scene' is not a built-in scene"));

  const auto bad = dir.write("bad.scene.json", R"({"effects": ["ao"], "resolution": [0, 10]})");
  r = runFxtruth(dir, "gbuffer " + bad.string() + " -o " + dir.path().string());
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("bad.scene.json: resolution"));

  r = runFxtruth(dir, "gbuffer floor-wall --resolution 0 5 -o " + dir.path().string());
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--resolution"));

  r = runFxtruth(dir, "frobnicate");
  EXPECT_NE(r.exitCode, 0);
}

}  // namespace
}  // namespace fxt::cli_test
