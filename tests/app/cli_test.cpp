// End-to-end: the fxtruth binary as a user runs it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <sys/wait.h>

#include "core/image_io.h"
#include "support/temp_dir.h"

namespace fxt {
namespace {

using ::testing::HasSubstr;

struct Result {
  int exitCode = -1;
  std::string output;  // stdout and stderr together
};

Result runFxtruth(const std::string& args) {
  const std::string cmd = std::string(FXTRUTH_BINARY) + " " + args + " 2>&1";
  Result r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  while (std::fgets(buf.data(), buf.size(), pipe)) r.output += buf.data();
  const int status = ::pclose(pipe);
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

TEST(Cli, HelpOnEveryVerb) {
  for (const char* verb : {"", "scenes", "gbuffer"}) {
    const Result r = runFxtruth(std::string(verb) + " --help");
    EXPECT_EQ(r.exitCode, 0) << verb << "\n" << r.output;
    EXPECT_THAT(r.output, HasSubstr("Usage")) << verb;
  }
}

TEST(Cli, ScenesListsTheLibraryWithEffects) {
  const Result r = runFxtruth("scenes");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  for (const char* name : {"floor-wall", "cornell-box", "suzanne", "boombox", "hard-cases"}) {
    EXPECT_THAT(r.output, HasSubstr(name));
  }
  EXPECT_THAT(r.output, HasSubstr("ao,motion_blur"));
}

TEST(Cli, GBufferWritesTheExrWithEveryChannel) {
  testing::TempDir dir;
  const Result r = runFxtruth("-q gbuffer floor-wall cornell-box --resolution 48 27 --png -o " +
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
  Result r = runFxtruth("gbuffer no-such-scene -o " + dir.path().string());
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("'no-such-scene' is not a built-in scene"));

  const auto bad = dir.write("bad.scene.json", R"({"effects": ["ao"], "resolution": [0, 10]})");
  r = runFxtruth("gbuffer " + bad.string() + " -o " + dir.path().string());
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("bad.scene.json: resolution"));

  r = runFxtruth("gbuffer floor-wall --resolution 0 5 -o " + dir.path().string());
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--resolution"));

  r = runFxtruth("frobnicate");
  EXPECT_NE(r.exitCode, 0);
}

}  // namespace
}  // namespace fxt
