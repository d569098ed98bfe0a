#include "core/image.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"

namespace fxt::image_test {
namespace {

using ::testing::HasSubstr;

TEST(Image, ChannelsAreNamedPlanesInInsertionOrder) {
  Image image(4, 3);
  auto z = image.addChannel("gbuffer.Z", 2.5f);
  image.addChannel("ao.V", 1.0f);
  ASSERT_EQ(z.size(), 12u);
  z[image.index(3, 2)] = 7.0f;
  EXPECT_EQ(image.at("gbuffer.Z", 3, 2), 7.0f);
  EXPECT_EQ(image.at("gbuffer.Z", 0, 0), 2.5f);
  EXPECT_EQ(image.channelNames(), (std::vector<std::string>{"gbuffer.Z", "ao.V"}));
  EXPECT_TRUE(image.hasChannel("ao.V"));
  EXPECT_FALSE(image.hasChannel("ao.stderr"));
}

TEST(Image, MissingChannelErrorListsWhatExists) {
  Image image(2, 2);
  image.addChannel("color.R");
  try {
    (void)image.channel("color.G");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("color.G"));
    EXPECT_THAT(e.what(), HasSubstr("color.R"));
  }
}

TEST(Image, RejectsZeroNegativeAndAbsurdSizes) {
  EXPECT_THROW(Image(0, 10), Error);
  EXPECT_THROW(Image(10, -1), Error);
  EXPECT_THROW(Image(100000, 10), Error);
  EXPECT_NO_THROW(Image(1, 1));
}

TEST(CheckMacros, PrintBothValues) {
  try {
    FXT_CHECK_EQ(2 + 2, 5);
    FAIL();
  } catch (const InvariantError& e) {
    EXPECT_THAT(e.what(), HasSubstr("(4 vs 5)"));
  }
}

}  // namespace
}  // namespace fxt::image_test
