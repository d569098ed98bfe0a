// The motion blur on lavapipe against numbers computed here from the published formulas, not
// from the C++ twin or the shared constants: the reconstruction of a one-row image whose pixels
// were chosen to reach every case of McGuire et al. 2012's filter as the seed tunes it
// (foreground cone, background cone, mutually blurry cylinders with their smooth edge, the
// soft depth ramp, the center weight with its 1/2-px floor), and the 8- and 16-bit UNORM
// velocity encodes on values whose levels were worked out by hand. A change to a shared
// constant or the same change in shader and twin fails here, where the parity tests cannot see it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "effects/motionblur/motion_blur_effect.h"
#include "effects_test_support.h"

namespace fxt::motion_blur_oracle_test {
namespace {

using testing::lavapipe;

// The constants, as published (docs/effects-motion-blur.md, "Reconstruction"; McGuire,
// Hennessy, Bukowski and Osman, "A Reconstruction Filter for Plausible Motion Blur", I3D 2012,
// and the SIGGRAPH 2012 seed talk). Written here on purpose: a change in
// shaders/motionblur/motion_blur_shared.h must fail this test.
constexpr double kMinSpeed = 0.5;        // |V| floored at half a pixel (McGuire et al. 2012, sec. 3)
constexpr double kStillSpeed = 0.5;      // the "branch on velocity": |v_N| <= 1/2 px keeps the pixel
constexpr double kMutualWeight = 2.0;    // the mutually blurry term's factor (McGuire et al. 2012, Listing 3)
constexpr double kCylinderEdge0 = 0.95;  // cylinder(d, s) = 1 - smoothstep(0.95 s, 1.05 s, d)
constexpr double kCylinderEdge1 = 1.05;

constexpr int kWidth = 24;

struct Pixel {
  double r, g, b;
  double vx, vy;  // px
  double z;       // linear depth
};

// A one-row scene, one tile (tile size = width), so that v_N is the row's fastest velocity:
//   0..7   static background, depth 5
//   8..11  a foreground bar, depth 1, moving 6 px right: the fastest, so v_N = (6, 0)
//   12..15 static background, depth 5
//   16..19 a second object, depth 3, moving 4.125 px left: its taps 4 px apart sit on the
//          cylinder's smooth edge off its middle (d = 0.97 s; at d = s any edge width gives 1/2)
//   20..21 its continuation 0.04 behind it (depth 3.04): inside the 0.1 soft depth extent
//   22..23 static background, depth 5
std::vector<Pixel> scene() {
  std::vector<Pixel> p(kWidth);
  for (int x = 0; x < kWidth; ++x) {
    Pixel& q = p[static_cast<std::size_t>(x)];
    q.r = (x + 1) / 25.0;
    q.g = 1.0 - x / 30.0;
    q.b = (x % 3) / 3.0;
    q.vx = 0.0;
    q.vy = 0.0;
    q.z = 5.0;
    if (x >= 8 && x <= 11) q.vx = 6.0, q.z = 1.0;
    if (x >= 16 && x <= 19) q.vx = -4.125, q.z = 3.0;
    if (x >= 20 && x <= 21) q.vx = -4.125, q.z = 3.04;
  }
  return p;
}

struct Options {
  int taps = 5;
  JitterPattern jitter = JitterPattern::None;
  bool alternate = false;
  double centerWeight = 1.0;
  double softDepthExtent = 0.1;
};

struct Coverage {
  int foreground = 0;   // a tap in front, reaching over its own speed, not behind
  int background = 0;   // a tap behind, seen over the center's speed, not in front
  int mutual = 0;       // both cylinders overlap
  int cylinderEdge = 0; // a cylinder strictly between 0 and 1
  int softDepth = 0;    // a depth compare strictly between 0 and 1
  int alongCenter = 0;  // taps that followed v_C
};

double clamp01(double v) { return std::clamp(v, 0.0, 1.0); }
double cone(double d, double s) { return clamp01(1.0 - d / s); }
double smoothstep(double e0, double e1, double x) {
  const double t = clamp01((x - e0) / (e1 - e0));
  return t * t * (3.0 - 2.0 * t);
}
double cylinder(double d, double s) { return 1.0 - smoothstep(kCylinderEdge0 * s, kCylinderEdge1 * s, d); }
double softDepth(double za, double zb, double extent) { return clamp01(1.0 - (za - zb) / extent); }

// The per-pixel offset of the filter in tap spacings: the current generation's checkerboard
// (+-1/4, docs/effects-motion-blur.md), or none.
double jitterAt(int x, int y, JitterPattern j) {
  if (j == JitterPattern::Checkerboard) return ((x + y) % 2 == 0) ? -0.25 : 0.25;
  return 0.0;
}

// The reconstruction of pixel x, in double, from the formulas of docs/effects-motion-blur.md.
glm::dvec3 reconstruct(const std::vector<Pixel>& p, int x, glm::dvec2 vN, const Options& o, Coverage& cov) {
  const Pixel& X = p[static_cast<std::size_t>(x)];
  if (std::hypot(vN.x, vN.y) <= kStillSpeed) return {X.r, X.g, X.b};
  const glm::dvec2 vC(X.vx, X.vy);
  const double speedC = std::max(std::hypot(vC.x, vC.y), kMinSpeed);
  const bool centerMoves = std::hypot(vC.x, vC.y) > kMinSpeed;
  double weight = o.centerWeight / speedC;
  glm::dvec3 sum = glm::dvec3(X.r, X.g, X.b) * weight;
  const double j = jitterAt(x, 0, o.jitter);
  const int middle = (o.taps - 1) / 2;
  for (int i = 0; i < o.taps; ++i) {
    if (i == middle) continue;
    // Taps at odd rank from the center follow v_N, at even rank v_C (when it moves).
    const bool alongC = o.alternate && centerMoves && std::abs(i - middle) % 2 == 0;
    cov.alongCenter += alongC;
    const glm::dvec2 v = alongC ? vC : vN;
    const double t = -1.0 + 2.0 * (i + j + 1.0) / (o.taps + 1.0);
    const int yx = std::clamp(static_cast<int>(std::floor(x + v.x * t + 0.5)), 0, kWidth - 1);
    const int yy = std::clamp(static_cast<int>(std::floor(0.0 + v.y * t + 0.5)), 0, 0);
    const double d = std::hypot(yx - x, yy);
    const Pixel& Y = p[static_cast<std::size_t>(yx)];
    const double speedY = std::max(std::hypot(Y.vx, Y.vy), kMinSpeed);
    const double inFront = softDepth(Y.z, X.z, o.softDepthExtent);
    const double behind = softDepth(X.z, Y.z, o.softDepthExtent);
    const double fg = inFront * cone(d, speedY);
    const double bg = behind * cone(d, speedC);
    const double mutual = kMutualWeight * cylinder(d, speedY) * cylinder(d, speedC);
    cov.foreground += fg > 0.0 && behind == 0.0;
    cov.background += bg > 0.0 && inFront == 0.0;
    cov.mutual += mutual > 0.0;
    for (double c : {cylinder(d, speedY), cylinder(d, speedC)}) cov.cylinderEdge += c > 0.0 && c < 1.0;
    for (double s : {inFront, behind}) cov.softDepth += s > 0.0 && s < 1.0;
    const double alpha = fg + bg + mutual;
    weight += alpha;
    sum += alpha * glm::dvec3(Y.r, Y.g, Y.b);
  }
  return sum / weight;
}

MotionBlurInputs inputsOf(const std::vector<Pixel>& p) {
  MotionBlurInputs in{TexelGrid<glm::vec4>(kWidth, 1), TexelGrid<glm::vec2>(kWidth, 1), TexelGrid<float>(kWidth, 1)};
  for (int x = 0; x < kWidth; ++x) {
    const Pixel& q = p[static_cast<std::size_t>(x)];
    in.color.at(x, 0) = glm::vec4(float(q.r), float(q.g), float(q.b), 1.0f);
    in.velocity.at(x, 0) = glm::vec2(float(q.vx), float(q.vy));
    in.depth.at(x, 0) = float(q.z);
  }
  return in;
}

MotionBlurSettings settingsOf(const Options& o) {
  MotionBlurSettings s;
  s.taps = o.taps;
  s.maxRadius = ScreenLength{8.0};  // every velocity above is k / 8 of it: the float encode is exact
  s.tileSize = ScreenLength{double(kWidth)};
  s.jitter = o.jitter;
  s.softDepthExtent = o.softDepthExtent;
  s.centerWeight = o.centerWeight;
  s.velocityEncoding = VelocityEncoding::Float;
  s.branchOnVelocity = true;
  s.alternateVelocities = o.alternate;
  return s;
}

void expectOracle(const Options& o) {
  const std::vector<Pixel> p = scene();
  const MotionBlurEffect effect(lavapipe(), testing::builtinShaders(), settingsOf(o));
  const MotionBlurRun run = effect.run(inputsOf(p), {.keepIntermediates = true});
  // One tile: its max and its neighborhood's are the bar's velocity.
  ASSERT_EQ(run.intermediates->neighborMax.at(0, 0), glm::vec2(6.0f, 0.0f));
  Coverage cov;
  double worst = 0.0;
  for (int x = 0; x < kWidth; ++x) {
    const glm::dvec3 want = reconstruct(p, x, {6.0, 0.0}, o, cov);
    const glm::vec4 got = run.output.at(x, 0);
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(got[c], want[c], 2e-5) << "pixel " << x << " channel " << c;
      worst = std::max(worst, std::abs(got[c] - want[c]));
    }
  }
  // The row reaches every case of the filter (so a wrong term cannot hide behind a zero).
  EXPECT_GT(cov.foreground, 0);
  EXPECT_GT(cov.background, 0);
  EXPECT_GT(cov.mutual, 0);
  EXPECT_GT(cov.cylinderEdge, 0);
  EXPECT_GT(cov.softDepth, 0);
  if (o.alternate) {
    EXPECT_GT(cov.alongCenter, 0);
  }
  ::testing::Test::RecordProperty("worst_abs_error", std::to_string(worst));
}

TEST(MotionBlurOracle, ReconstructionIsThePublishedFilterWithoutJitter) { expectOracle({}); }

TEST(MotionBlurOracle, ReconstructionIsThePublishedFilterWithCheckerboardAndAlternation) {
  expectOracle({.taps = 7, .jitter = JitterPattern::Checkerboard, .alternate = true});
}

TEST(MotionBlurOracle, CenterWeightScalesTheCenterOverItsFlooredSpeed) {
  expectOracle({.taps = 5, .centerWeight = 3.0});
  expectOracle({.taps = 9, .centerWeight = 0.25, .softDepthExtent = 0.05});
}

TEST(MotionBlurOracle, AStillPixelNextToTheBarTakesTheBarByHand) {
  // Pixel 12, static background right of the bar, 5 taps along v_N = (6, 0) without jitter:
  // t = -2/3, -1/3, 1/3, 2/3 read pixels 8, 10, 14, 16 at d = 4, 2, 2, 4.
  //   8, 10: the bar, in front (inFront 1, behind 0), speed 6: cone = 1 - 4/6 = 1/3, 1 - 2/6 = 2/3;
  //          the center's cylinder (speed 1/2) is 0 at d >= 0.525: no mutual term.
  //   14:    background at the same depth: both compares 1, but cones and cylinders of
  //          speed 1/2 are 0 at d = 2: weight 0.
  //   16:    the second object at depth 3, in front, speed 4.125: cone = 1 - 4 / 4.125 = 1/33,
  //          and the center's cylinder is 0: no mutual term.
  // Center: 1 / max(0, 1/2) = 2. So out = (2 C12 + C8 / 3 + 2 C10 / 3 + C16 / 33) / (3 + 1/33).
  const std::vector<Pixel> p = scene();
  const MotionBlurEffect effect(lavapipe(), testing::builtinShaders(), settingsOf({}));
  const MotionBlurRun run = effect.run(inputsOf(p));
  auto c = [&](int x) { return glm::dvec3(p[x].r, p[x].g, p[x].b); };
  const glm::dvec3 want = (2.0 * c(12) + c(8) / 3.0 + 2.0 * c(10) / 3.0 + c(16) / 33.0) / (3.0 + 1.0 / 33.0);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(run.output.at(12, 0)[k], want[k], 1e-5) << k;
  // Pixel 2, far from anything that moves: its own color, exactly.
  for (int k = 0; k < 3; ++k) EXPECT_EQ(run.output.at(2, 0)[k], float(c(2)[k])) << k;
}

TEST(MotionBlurOracle, UnormVelocityEncodesRoundHalfUpAndKeepBothEnds) {
  // Max radius 8 px: e = v / 16 + 1/2, stored as floor(e (2^b - 1) + 1/2) / (2^b - 1).
  // The levels below were worked out by hand:
  //   v      e        e * 255     level  e * 65535       level
  //   -8     0        0           0      0               0       (exact end)
  //    8     1        255         255    65535           65535   (exact end)
  //    0     0.5      127.5       128    32767.5         32768   (the half rounds up)
  //    2     0.625    159.375     159    40959.375       40959
  //   -3     0.3125   79.6875     80     20479.6875      20480
  //    6     0.875    223.125     223    57343.125       57343
  //  -100    clamped to -8: 0 / 0;  +1e30: clamped to 8: 255 / 65535
  struct Case {
    float v;
    int level8, level16;
  };
  const std::vector<Case> cases = {{-8.0f, 0, 0},     {8.0f, 255, 65535},  {0.0f, 128, 32768}, {2.0f, 159, 40959},
                                   {-3.0f, 80, 20480}, {6.0f, 223, 57343}, {-100.0f, 0, 0},   {1e30f, 255, 65535}};
  const int w = static_cast<int>(cases.size());
  MotionBlurInputs in{TexelGrid<glm::vec4>(w, 1), TexelGrid<glm::vec2>(w, 1), TexelGrid<float>(w, 1)};
  for (int x = 0; x < w; ++x) {
    in.color.at(x, 0) = glm::vec4(0.5f);
    // x carries the case; y is 0 (e = 1/2) so that the clamp to the radius keeps x's value.
    in.velocity.at(x, 0) = glm::vec2(cases[static_cast<std::size_t>(x)].v, 0.0f);
    in.depth.at(x, 0) = 1.0f;
  }
  for (auto encoding : {VelocityEncoding::Unorm8, VelocityEncoding::Unorm16, VelocityEncoding::Float}) {
    SCOPED_TRACE(encodingName(encoding));
    MotionBlurSettings s;
    s.maxRadius = ScreenLength{8.0};
    s.velocityEncoding = encoding;
    const MotionBlurEffect effect(lavapipe(), testing::builtinShaders(), s);
    const MotionBlurRun run = effect.run(in, {.keepIntermediates = true});
    for (int x = 0; x < w; ++x) {
      const Case& k = cases[static_cast<std::size_t>(x)];
      const glm::vec4 packed = run.intermediates->packed.at(x, 0);
      double wantX = 0.0, wantY = 0.0;
      if (encoding == VelocityEncoding::Unorm8) {
        wantX = k.level8 / 255.0, wantY = 128 / 255.0;
      } else if (encoding == VelocityEncoding::Unorm16) {
        wantX = k.level16 / 65535.0, wantY = 32768 / 65535.0;
      } else {
        wantX = std::clamp(double(k.v), -8.0, 8.0) / 16.0 + 0.5, wantY = 0.5;
      }
      EXPECT_NEAR(packed.x, wantX, 1e-7) << "v = " << k.v;
      EXPECT_NEAR(packed.y, wantY, 1e-7) << "v = " << k.v;
      if (wantX == 0.0 || wantX == 1.0) {
        EXPECT_EQ(packed.x, float(wantX)) << "the ends are exact";
      }
      EXPECT_EQ(packed.z, 1.0f) << "depth passes through";
    }
  }
}

}  // namespace
}  // namespace fxt::motion_blur_oracle_test
