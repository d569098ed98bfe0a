// The precision the production formats lose, measured over many samples against its closed form
// (docs/stability.md, "Closed forms"): within a factor of 2 (the measured worst case lies in
// [1/2, 1] of the bound; the rms of a uniform rounding error is 1/sqrt(3) of its worst).
//
// Depth: the stored value of d(z) read back through the shaders' own linearization
// (aomath::cameraSpaceZ, in double so that only the format's rounding is measured; the float
// arithmetic is bounded by ao_precision_test.cpp). A rounding error e of the device depth moves
// linear depth by z(d +- e) - z(d), to first order e / |dd/dz| with dd/dz = f n / (z^2 (f - n));
// the bounds use the exact difference (the first order is short by |dz| / z, 6e-4 at 1 km).
//  - D24: the 24-bit step rounds to half a step, 1 / (2 (2^24 - 1)), and the shader reads it as a
//    float (an r32f image, as hardware converts UNORM to float), which may add up to half a float
//    step of d (2^-25 near 1): at most one D24 step in all, |dz| <= z^2 (f - n) / ((2^24 - 1) f n),
//    the z^2 / (near 2^24).
//  - D32F standard: d -> 1 away from near, where a float step is 2^-24: e <= halfUlp(d) =
//    2^(floor(log2 d) - 24), so D32F is barely better than D24 there.
//  - D32F reversed: d ~ near / z, a float keeps d to a relative halfUlp(d) / d in
//    (2^-25, 2^-24], and |dz| / z = (e / d) (f - z) / f: near float epsilon relative at any z.
// Velocity: the encodings store v / (2 R) + 1/2 in 8 or 16 bits; decoding errs by half an LSB,
// R / 255 or R / 65535 px per component.
// Position: a float world coordinate x is x to half a float step, 2^(floor(log2 |x|) - 24),
// about |x| 2^-24.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "effects/ao/ao_math.h"
#include "effects/ao/production_formats.h"
#include "effects/motionblur/motion_blur_math.h"

namespace fxt::format_precision_test {
namespace {

constexpr double kNear = 0.05;
constexpr double kFar = 1e4;
constexpr int kSamples = 20000;

double halfUlp(double v) { return std::ldexp(1.0, std::ilogb(v) - 24); }  // of a float near v

struct Measured {
  double worst = 0.0;     // max |error| / bound
  double rms = 0.0;       // rms(|error| / bound)
};

aomath::Constants<double> depthConstants(DepthFormat format, bool reversed) {
  AoEffectSettings s = kAoDx11;
  s.depthFormat = format;
  s.reversedZ = reversed;
  AoCamera camera;
  camera.nearPlane = kNear;
  camera.farPlane = kFar;
  return aomath::Constants<double>(resolveAoEffect(s, camera, 64, 36));
}

// Linear depth in [z0, 1.05 z0] through `format`, its error against `bound(z)`.
template <typename Bound>
Measured depthError(DepthFormat format, bool reversed, double z0, Bound bound, bool relative) {
  const auto c = depthConstants(format, reversed);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(z0, 1.05 * z0);
  Measured m;
  for (int i = 0; i < kSamples; ++i) {
    const double z = u(rng);
    const float stored = storedDepth(deviceDepth(z, kNear, kFar, reversed), format);
    const double read = aomath::cameraSpaceZ(double(stored), c);
    const double err = std::abs(read - z) / (relative ? z : 1.0) / bound(z);
    m.worst = std::max(m.worst, err);
    m.rms += err * err;
  }
  m.rms = std::sqrt(m.rms / kSamples);
  return m;
}

// Linear depth of device depth d (the inverse of deviceDepth), and how far an error of e in d
// moves it (the larger side).
double depthOf(double d, bool reversed) {
  return reversed ? kNear * kFar / (kNear + d * (kFar - kNear)) : kNear * kFar / (kFar - d * (kFar - kNear));
}
double depthMove(double z, double e, bool reversed) {
  const double d = deviceDepth(z, kNear, kFar, reversed);
  return std::max(std::abs(depthOf(d + e, reversed) - z), std::abs(depthOf(std::max(d - e, 0.0), reversed) - z));
}

// `rms`: what a rounding error uniform over +-bound has (1/sqrt(3)); D24's own rounding is
// uniform over half its bound.
void expectWithinFactorTwo(const Measured& m, const std::string& what, double rms = 1.0 / std::sqrt(3.0)) {
  std::printf("%-32s worst %.3f rms %.3f of the closed form\n", what.c_str(), m.worst, m.rms);
  EXPECT_LE(m.worst, 1.0 + 1e-6) << what;  // never past the bound
  // 20000 uniform errors come within 1e-4 of their largest possible one.
  EXPECT_GE(m.worst, 0.5 * (1.0 - 1e-3)) << what;
  EXPECT_GE(m.rms, 0.5 * rms) << what;
  EXPECT_LE(m.rms, 2.0 * rms) << what;
}

TEST(FormatPrecision, D24LinearDepthErrorGrowsAsZSquaredOverNear) {
  for (double z0 : {0.2, 1.0, 10.0, 100.0, 1000.0}) {
    const auto bound = [](double z) { return depthMove(z, 1.0 / 16777215.0, false); };
    expectWithinFactorTwo(depthError(DepthFormat::D24, false, z0, bound, false), fmt::format("d24 z={}", z0),
                          0.5 / std::sqrt(3.0));
    // That is the z^2 / (near 2^24) to first order.
    EXPECT_NEAR(bound(z0) / (z0 * z0 / (kNear * 0x1p24)), 1.0, 0.01);
  }
}

TEST(FormatPrecision, D32FStandardDepthErrorFollowsTheFloatStepOfD) {
  for (double z0 : {0.2, 1.0, 10.0, 100.0, 1000.0}) {
    const auto bound = [](double z) { return depthMove(z, halfUlp(deviceDepth(z, kNear, kFar, false)), false); };
    expectWithinFactorTwo(depthError(DepthFormat::D32F, false, z0, bound, false), fmt::format("d32f z={}", z0));
  }
}

TEST(FormatPrecision, D32FReversedDepthStaysNearFloatEpsilonRelative) {
  for (double z0 : {0.2, 1.0, 10.0, 100.0, 1000.0, 5000.0}) {
    const auto bound = [](double z) { return depthMove(z, halfUlp(deviceDepth(z, kNear, kFar, true)), true) / z; };
    expectWithinFactorTwo(depthError(DepthFormat::D32F, true, z0, bound, true), fmt::format("d32f-reversed z={}", z0));
    // And the bound itself is float epsilon's order at every distance (not z / near's).
    EXPECT_LE(bound(z0), 0x1p-24 * (1.0 + 1e-6)) << z0;
    EXPECT_GE(bound(1.05 * z0), 0x1p-27) << z0;
  }
}

TEST(FormatPrecision, VelocityEncodingsErrWithinHalfAnLsb) {
  std::mt19937_64 rng(11);
  for (double radius : {1.0, 20.0, 300.0}) {
    std::uniform_real_distribution<double> u(-radius, radius);
    for (auto [encoding, steps] : {std::pair{VelocityEncoding::Unorm8, 255.0}, std::pair{VelocityEncoding::Unorm16, 65535.0}}) {
      const double halfLsb = radius / steps;
      Measured dbl, flt;
      for (int i = 0; i < kSamples; ++i) {
        const glm::dvec2 v(u(rng), u(rng));
        const auto rd = mbmath::decodeVelocity(mbmath::quantizeEncoded(mbmath::encodeVelocity(v, radius), encoding), radius);
        const glm::vec2 vf(v);
        const auto rf = mbmath::decodeVelocity(
            mbmath::quantizeEncoded(mbmath::encodeVelocity(vf, float(radius)), encoding), float(radius));
        for (int c = 0; c < 2; ++c) {
          const double ed = std::abs(rd[c] - v[c]) / halfLsb, ef = std::abs(double(rf[c]) - double(vf[c])) / halfLsb;
          dbl.worst = std::max(dbl.worst, ed);
          flt.worst = std::max(flt.worst, ef);
          dbl.rms += ed * ed;
          flt.rms += ef * ef;
        }
      }
      dbl.rms = std::sqrt(dbl.rms / (2 * kSamples));
      flt.rms = std::sqrt(flt.rms / (2 * kSamples));
      const std::string what = fmt::format("{} R={}", encodingName(encoding), radius);
      expectWithinFactorTwo(dbl, what + " (double)");
      // The float twin's own roundings add a few float steps of the encoded value and of R:
      // about 1% of a 16-bit LSB.
      std::printf("%-32s worst %.4f (float)\n", what.c_str(), flt.worst);
      EXPECT_LE(flt.worst, 1.05) << what;
      EXPECT_GE(flt.worst, 0.5) << what;
    }
  }
}

TEST(FormatPrecision, FloatPositionsAtDistanceDAreKnownToAboutDTimes2ToTheMinus24) {
  std::mt19937_64 rng(13);
  for (double d : {1.0, 37.0, 1e3, 4096.0 * 1.3, 1e5}) {
    std::uniform_real_distribution<double> u(d, 1.01 * d);
    Measured m;
    for (int i = 0; i < kSamples; ++i) {
      const double x = u(rng);
      const double err = std::abs(double(static_cast<float>(x)) - x) / (d * 0x1p-24);
      m.worst = std::max(m.worst, err);
      m.rms += err * err;
    }
    m.rms = std::sqrt(m.rms / kSamples);
    std::printf("position d=%-10g worst %.3f rms %.3f of d 2^-24\n", d, m.worst, m.rms);
    // Half a float step lies in (d 2^-25, d 2^-24] relative to d: the worst in [1/2, 1].
    EXPECT_LE(m.worst, 1.01) << d;
    EXPECT_GE(m.worst, 0.5 * 0.99) << d;
  }
}

}  // namespace
}  // namespace fxt::format_precision_test
