// Masks on synthetic G-buffers whose answer is known pixel by pixel.
#include "metrics/mask.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/math.h"
#include "synthetic.h"

namespace fxt::metrics::mask_test {
namespace {

using fxt::testing::planeImage;
using ::testing::HasSubstr;

constexpr const char* kDepth = "gbuffer.Z";

// Left half at depth 1, right half at depth 2: a vertical step between x = 5 and x = 6.
Image depthStep(int w = 12, int h = 8, float nearZ = 1.0f, float farZ = 2.0f) {
  return planeImage(w, h, kDepth, [&](int x, int) { return x < w / 2 ? nearZ : farZ; });
}

std::vector<int> markedColumns(const Mask& m) {
  std::vector<int> columns;
  for (int x = 0; x < m.width(); ++x) {
    int n = 0;
    for (int y = 0; y < m.height(); ++y) n += m.at(x, y);
    if (n == m.height()) {
      columns.push_back(x);
    } else {
      EXPECT_EQ(n, 0) << "column " << x << " is partly marked";
    }
  }
  return columns;
}

TEST(EdgeMask, MarksExactlyThePixelsOnBothSidesOfADepthStep) {
  for (auto hood : {Neighborhood::kFour, Neighborhood::kEight}) {
    const Mask m = edgeMask(depthStep(), kDepth, {0.1, hood, 0});
    EXPECT_EQ(m.name(), "edges");
    EXPECT_THAT(markedColumns(m), ::testing::ElementsAre(5, 6));
    EXPECT_EQ(m.count(), 16u);
  }
}

TEST(EdgeMask, ThresholdIsRelativeSoItHoldsAtAnyDistance) {
  // A 5% jump: below a 10% threshold, above a 4% one, at 10 m and at 1000 m alike.
  for (float scale : {10.0f, 1000.0f}) {
    const Image g = depthStep(12, 8, scale, 1.05f * scale);
    EXPECT_EQ(edgeMask(g, kDepth, {0.1, Neighborhood::kFour, 0}).count(), 0u);
    EXPECT_EQ(edgeMask(g, kDepth, {0.04, Neighborhood::kFour, 0}).count(), 16u);
  }
}

TEST(EdgeMask, SmoothSlopeHasNoEdges) {
  const Image ramp =
      planeImage(16, 8, kDepth, [](int x, int y) { return 1.0 + 0.02 * x + 0.01 * y; });
  EXPECT_EQ(edgeMask(ramp, kDepth).count(), 0u);
}

TEST(EdgeMask, EightNeighborsAlsoSeeDiagonals) {
  Image g = planeImage(7, 7, kDepth, [](int x, int y) { return x == 3 && y == 3 ? 5.0 : 1.0; });
  EXPECT_EQ(edgeMask(g, kDepth, {0.1, Neighborhood::kFour, 0}).count(), 5u);   // center + 4
  EXPECT_EQ(edgeMask(g, kDepth, {0.1, Neighborhood::kEight, 0}).count(), 9u);  // center + 8
}

TEST(EdgeMask, SilhouettesAgainstSkyAreEdgesButSkyIsNot) {
  const Image g = depthStep(12, 8, 1.0f, kInfinity);
  const Mask m = edgeMask(g, kDepth, {0.1, Neighborhood::kFour, 0});
  EXPECT_THAT(markedColumns(m), ::testing::ElementsAre(5));
  // Dilation grows the band on the surface side only.
  const Mask wide = edgeMask(g, kDepth, {0.1, Neighborhood::kFour, 2});
  EXPECT_THAT(markedColumns(wide), ::testing::ElementsAre(3, 4, 5));
}

TEST(EdgeMask, DilationGrowsTheBandBySquareRadius) {
  const Mask m = edgeMask(depthStep(), kDepth, {0.1, Neighborhood::kFour, 1});
  EXPECT_THAT(markedColumns(m), ::testing::ElementsAre(4, 5, 6, 7));
  Mask dot("dot", 12, 12);
  dot.set(4, 4, true);
  EXPECT_EQ(dilate(dot, 2).count(), 25u);
  dot.set(11, 11, true);  // clipped at the corner: 3 x 3
  EXPECT_EQ(dilate(dot, 2).count(), 25u + 9u);
}

TEST(EdgeMask, RejectsBrokenDepthAndSettings) {
  Image g = depthStep();
  g.channel(kDepth)[g.index(3, 2)] = std::nanf("");
  try {
    (void)edgeMask(g, kDepth);
    FAIL() << "NaN depth accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("(3, 2)"));
    EXPECT_THAT(e.what(), HasSubstr(kDepth));
  }
  g.channel(kDepth)[g.index(3, 2)] = 0.0f;
  EXPECT_THROW((void)edgeMask(g, kDepth), Error);
  EXPECT_THROW((void)edgeMask(depthStep(), kDepth, {0.0, Neighborhood::kFour, 0}), Error);
  EXPECT_THROW((void)edgeMask(depthStep(), kDepth, {0.1, Neighborhood::kFour, -1}), Error);
  EXPECT_THROW((void)edgeMask(depthStep(), "gbuffer.W"), Error);
}

Image velocities() {
  // Pixel (x, 0): speeds 0, 0.42, 0.5 (exactly the threshold), 5, and a moving row below.
  Image g(4, 2);
  auto vx = g.addChannel("velocity.X");
  auto vy = g.addChannel("velocity.Y");
  const float speeds[4][2] = {{0, 0}, {0.3f, 0.3f}, {0.0f, -0.5f}, {3, 4}};
  for (std::size_t x = 0; x < 4; ++x) {
    vx[x] = speeds[x][0], vy[x] = speeds[x][1];
    vx[4 + x] = -2.0f, vy[4 + x] = 0.0f;
  }
  return g;
}

TEST(MovingMask, MarksSpeedsAboveTheThresholdAndStaticIsTheRestOfValid) {
  const Image g = velocities();
  const Mask moving = movingMask(g, {"velocity.X", "velocity.Y"}, {0.5});
  EXPECT_FALSE(moving.at(0, 0));
  EXPECT_FALSE(moving.at(1, 0));
  EXPECT_FALSE(moving.at(2, 0));  // |v| = 0.5 is not above 0.5
  EXPECT_TRUE(moving.at(3, 0));
  for (int x = 0; x < 4; ++x) EXPECT_TRUE(moving.at(x, 1));

  Mask valid("valid", 4, 2, true);
  valid.set(0, 0, false);  // sky
  const Mask still = staticMask(valid, moving);
  EXPECT_EQ(still.name(), "static");
  EXPECT_EQ(still.count(), 2u);  // (1, 0) and (2, 0)
  EXPECT_TRUE(still.at(1, 0) && still.at(2, 0));
}

TEST(MovingMask, RejectsNonFiniteVelocityNamingIt) {
  Image g = velocities();
  g.channel("velocity.Y")[5] = kInfinity;
  try {
    (void)movingMask(g, {"velocity.X", "velocity.Y"});
    FAIL() << "infinite velocity accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("velocity.Y"));
    EXPECT_THAT(e.what(), HasSubstr("(1, 1)"));
  }
  EXPECT_THROW((void)movingMask(velocities(), {"velocity.X", "velocity.Y"}, {-1.0}), Error);
}

TEST(ValidMask, ExcludesNonFiniteReferenceAndSky) {
  Image ref = planeImage(4, 3, "ao.V", [](int x, int) { return x == 0 ? NAN : 0.5; });
  EXPECT_EQ(validMask(ref, {"ao.V"}).count(), 9u);
  Image g = planeImage(4, 3, kDepth, [](int, int y) { return y == 0 ? kInfinity : 3.0f; });
  const Mask v = validMask(ref, {"ao.V"}, SkyFromDepth{&g, kDepth});
  EXPECT_EQ(v.name(), "valid");
  EXPECT_EQ(v.count(), 6u);  // x > 0 and y > 0
  EXPECT_FALSE(v.at(1, 0));
  EXPECT_TRUE(v.at(1, 1));

  Image small = planeImage(2, 3, kDepth, [](int, int) { return 1.0; });
  try {
    (void)validMask(ref, {"ao.V"}, SkyFromDepth{&small, kDepth});
    FAIL() << "size mismatch accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("2x3"));
    EXPECT_THAT(e.what(), HasSubstr("4x3"));
  }
  EXPECT_THROW((void)validMask(ref, {}), Error);
}

TEST(MaskAlgebra, IntersectSubtractAndSizeMismatch) {
  Mask a("a", 3, 1), b("b", 3, 1);
  a.set(0, true), a.set(1, true);
  b.set(1, true), b.set(2, true);
  const Mask both = intersect(a, b, "a&b");
  EXPECT_EQ(both.count(), 1u);
  EXPECT_TRUE(both[1]);
  const Mask only = subtract(a, b, "a-b");
  EXPECT_EQ(only.count(), 1u);
  EXPECT_TRUE(only[0]);
  try {
    (void)intersect(a, Mask("c", 2, 2), "x");
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("'a' is 3x1"));
    EXPECT_THAT(e.what(), HasSubstr("'c' is 2x2"));
  }
  EXPECT_THROW(Mask("z", 0, 4), Error);
}

}  // namespace
}  // namespace fxt::metrics::mask_test
