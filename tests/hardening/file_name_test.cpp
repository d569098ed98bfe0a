// safeFileStem: whatever a scene's name holds, one harmless file-name stem comes out.
#include "core/file_name.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <random>

namespace fxt::file_name_test {
namespace {

TEST(SafeFileStem, KeepsOrdinaryNames) {
  EXPECT_EQ(safeFileStem("cornell-box"), "cornell-box");
  EXPECT_EQ(safeFileStem("Suzanne_v2.1"), "Suzanne_v2.1");
}

TEST(SafeFileStem, PathsBecomeOneComponent) {
  EXPECT_EQ(safeFileStem("../../x"), "_._.._x");
  EXPECT_EQ(safeFileStem("/etc/passwd"), "_etc_passwd");
  EXPECT_EQ(safeFileStem("a\\b"), "a_b");
  EXPECT_EQ(safeFileStem("C:x"), "C_x");
}

TEST(SafeFileStem, NeverEmptyHiddenDotOrDotDot) {
  EXPECT_EQ(safeFileStem(""), "_");
  EXPECT_EQ(safeFileStem("."), "_");
  EXPECT_EQ(safeFileStem(".."), "_.");
  EXPECT_EQ(safeFileStem(".bashrc"), "_bashrc");
}

TEST(SafeFileStem, ControlBytesAndUtf8AreMapped) {
  EXPECT_EQ(safeFileStem(std::string("a\0b", 3)), "a_b");
  EXPECT_EQ(safeFileStem("a\nb\tc"), "a_b_c");
  EXPECT_EQ(safeFileStem("caf\xc3\xa9"), "caf__");
}

TEST(SafeFileStem, LongNamesAreBoundedAndStayDistinct) {
  const std::string a(500, 'a');
  const std::string b = a + "b";
  EXPECT_EQ(safeFileStem(a).size(), kMaxFileStem);
  EXPECT_EQ(safeFileStem(a).substr(0, 80), a.substr(0, 80));
  EXPECT_NE(safeFileStem(a), safeFileStem(b));
  EXPECT_EQ(safeFileStem(std::string(kMaxFileStem, 'x')), std::string(kMaxFileStem, 'x'));
}

// Property over random bytes: a single path component of allowed characters, bounded, not
// special, and a fixed point (the stem of a stem is itself).
TEST(SafeFileStem, RandomBytesGiveOneSafeComponent) {
  std::mt19937 rng(7);
  for (int i = 0; i < 2000; ++i) {
    std::string name(rng() % 300, '\0');
    for (char& c : name) c = static_cast<char>(rng() % 256);
    const std::string stem = safeFileStem(name);
    ASSERT_FALSE(stem.empty());
    ASSERT_LE(stem.size(), kMaxFileStem);
    ASSERT_NE(stem.front(), '.');
    ASSERT_NE(stem, ".");
    ASSERT_NE(stem, "..");
    for (char c : stem) {
      ASSERT_TRUE(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-')
          << static_cast<int>(c);
    }
    const std::filesystem::path p = std::filesystem::path("out") / stem;
    ASSERT_EQ(p.parent_path(), "out");
    ASSERT_EQ(safeFileStem(stem), stem);
  }
}

}  // namespace
}  // namespace fxt::file_name_test
