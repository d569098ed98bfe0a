// The comparison entry point on a small synthetic AO frame with sky, a depth step and a moving
// object: rows per mask, the valid-pixel rule, error maps through EXR, the non-finite policy
// and config errors.
#include "metrics/comparison.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "core/image_io.h"
#include "support/temp_dir.h"
#include "synthetic.h"

namespace fxt::metrics::comparison_test {
namespace {

using fxt::testing::Rng;
using ::testing::HasSubstr;

constexpr int kW = 48, kH = 32;
constexpr int kSkyRows = 4;  // rows 0..3 are sky

// A G-buffer: sky on top, a floor at depth 4, a box at depth 2 in x in [16, 32) that moves.
Image gbuffer() {
  Image g(kW, kH);
  auto z = g.addChannel("gbuffer.Z");
  auto vx = g.addChannel("velocity.X");
  g.addChannel("velocity.Y");
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      const std::size_t i = g.index(x, y);
      const bool box = x >= 16 && x < 32 && y >= 12;
      z[i] = y < kSkyRows ? kInfinity : box ? 2.0f : 4.0f;
      vx[i] = box ? 3.0f : 0.0f;
    }
  }
  return g;
}

// GT AO: NaN on sky (as the truth writes it), with a stderr.
Image truth() {
  Image t(kW, kH);
  auto v = t.addChannel("ao.V");
  auto se = t.addChannel("ao.stderr");
  Rng rng(1);
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      const std::size_t i = t.index(x, y);
      v[i] = y < kSkyRows ? std::nanf("") : static_cast<float>(0.4 + 0.5 * rng.uniform());
      se[i] = y < kSkyRows ? std::nanf("") : 0.01f;
    }
  }
  return t;
}

Image offsetShader(const Image& t, float offset) {
  Image s(kW, kH);
  auto out = s.addChannel("ssao.V");
  const auto in = t.channel("ao.V");
  // The shader writes something (here 1) on sky; it must not matter.
  for (std::size_t i = 0; i < in.size(); ++i) out[i] = std::isfinite(in[i]) ? in[i] + offset : 1.0f;
  return s;
}

ComparisonConfig aoConfig(const Image& t, const Image& g) {
  ComparisonConfig c;
  c.referenceChannels = {"ao.V"};
  c.candidateChannels = {"ssao.V"};
  c.referenceStderrChannels = {"ao.stderr"};
  const Mask valid = validMask(t, {"ao.V"}, SkyFromDepth{&g, "gbuffer.Z"});
  const Mask moving = movingMask(g, {"velocity.X", "velocity.Y"});
  c.masks = {valid, edgeMask(g, "gbuffer.Z"), intersect(moving, valid, "moving"),
             staticMask(valid, moving)};
  return c;
}

TEST(Comparison, OneRowPerMaskWithEveryMetric) {
  const Image g = gbuffer(), t = truth();
  const Image s = offsetShader(t, 0.0625f);
  const ComparisonResult r = compare(t, s, aoConfig(t, g));
  EXPECT_EQ(r.validPixels, std::size_t(kW) * (kH - kSkyRows));
  EXPECT_EQ(r.nonFiniteCandidatePixels, 0u);
  ASSERT_EQ(r.rows.size(), 4u);
  EXPECT_EQ(r.rows[0].mask, "valid");
  EXPECT_EQ(r.rows[1].mask, "edges");
  EXPECT_EQ(r.rows[2].mask, "moving");
  EXPECT_EQ(r.rows[3].mask, "static");
  EXPECT_EQ(r.rows[0].pixels, r.validPixels);
  EXPECT_EQ(r.rows[2].pixels, 16u * (kH - 12));
  EXPECT_EQ(r.rows[2].pixels + r.rows[3].pixels, r.validPixels);
  // Edges (8 neighbors): the row under the sky; both sides of the box's left and right sides
  // (4 columns x 20 rows); above its top, the 16 floor pixels and the 2 diagonal corners; the
  // box's top row between its side columns (14).
  EXPECT_EQ(r.rows[1].pixels, std::size_t(kW) + 4u * 20u + 16u + 2u + 14u);
  for (const ComparisonRow& row : r.rows) {
    SCOPED_TRACE(row.mask);
    ASSERT_TRUE(row.error && row.ssim && row.flip && row.noiseAware && row.affine);
    EXPECT_NEAR(row.error->bias, 0.0625, 1e-6);
    EXPECT_NEAR(row.error->rmse, 0.0625, 1e-6);
    EXPECT_NEAR(row.error->p99, 0.0625, 1e-6);
    EXPECT_LT(*row.ssim, 1.0);
    EXPECT_GT(*row.flip, 0.0);
    EXPECT_NEAR(row.noiseAware->meanReferenceVariance, 1e-4, 1e-9);
    EXPECT_NEAR(row.affine->explainedShare, 1.0, 1e-6);  // a pure offset
  }
}

TEST(Comparison, IdenticalImagesScoreZeroErrorAndPerfectSimilarity) {
  const Image t = truth();
  ComparisonConfig c;
  c.referenceChannels = {"ao.V"};
  const ComparisonResult r = compare(t, t, c);
  ASSERT_EQ(r.rows.size(), 1u);
  EXPECT_EQ(r.rows[0].mask, "valid");  // no masks given: one row over the valid pixels
  EXPECT_EQ(r.rows[0].error->rmse, 0.0);
  EXPECT_TRUE(std::isinf(r.rows[0].error->psnr));
  EXPECT_EQ(*r.rows[0].ssim, 1.0);
  EXPECT_EQ(*r.rows[0].flip, 0.0);
  EXPECT_EQ(r.rows[0].affine->mseAfter, 0.0);
  EXPECT_FALSE(r.rows[0].noiseAware);  // no stderr channels named
}

TEST(Comparison, AMaskWithoutValidPixelsHasNoNumbers) {
  const Image g = gbuffer(), t = truth();
  ComparisonConfig c = aoConfig(t, g);
  Mask skyOnly("sky-only", kW, kH);
  for (int x = 0; x < kW; ++x) skyOnly.set(x, 0, true);
  c.masks = {skyOnly};
  const ComparisonResult r = compare(t, offsetShader(t, 0.1f), c);
  ASSERT_EQ(r.rows.size(), 1u);
  EXPECT_EQ(r.rows[0].pixels, 0u);
  EXPECT_FALSE(r.rows[0].error || r.rows[0].ssim || r.rows[0].flip || r.rows[0].noiseAware ||
               r.rows[0].affine);
}

TEST(Comparison, ErrorMapsAreWrittenAsExrWithNoDataOnSky) {
  const Image g = gbuffer(), t = truth();
  ComparisonConfig c = aoConfig(t, g);
  c.errorMaps = true;
  const ComparisonResult r = compare(t, offsetShader(t, -0.125f), c);
  ASSERT_TRUE(r.errorMaps);
  testing::TempDir dir;
  writeExr(*r.errorMaps, dir / "errors.exr");
  const Image back = readExr(dir / "errors.exr");
  // (EXR stores channels sorted by name.)
  EXPECT_THAT(back.channelNames(),
              ::testing::ElementsAre(errormap::kAbs, errormap::kFlip, errormap::kSigned));
  EXPECT_EQ(back.metadata().at("error.candidate_channels"), "ssao.V");
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      if (y < kSkyRows) {
        EXPECT_TRUE(std::isnan(back.at(errormap::kSigned, x, y)));
        EXPECT_TRUE(std::isnan(back.at(errormap::kFlip, x, y)));
      } else {
        EXPECT_NEAR(back.at(errormap::kSigned, x, y), -0.125f, 1e-6f);
        EXPECT_NEAR(back.at(errormap::kAbs, x, y), 0.125f, 1e-6f);
        EXPECT_GE(back.at(errormap::kFlip, x, y), 0.0f);
      }
    }
  }
  // The FLIP map pooled over the valid pixels is the row's FLIP.
  double sum = 0.0;
  for (int y = kSkyRows; y < kH; ++y)
    for (int x = 0; x < kW; ++x) sum += back.at(errormap::kFlip, x, y);
  EXPECT_NEAR(sum / double(r.validPixels), *r.rows[0].flip, 1e-6);
}

TEST(Comparison, NonFiniteCandidateIsRejectedOrExcludedAndCounted) {
  const Image g = gbuffer(), t = truth();
  Image s = offsetShader(t, 0.0625f);
  s.channel("ssao.V")[s.index(7, 9)] = std::nanf("");
  s.channel("ssao.V")[s.index(8, 20)] = kInfinity;
  ComparisonConfig c = aoConfig(t, g);
  try {
    (void)compare(t, s, c);
    FAIL() << "NaN candidate accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("2 non-finite pixels"));
    EXPECT_THAT(e.what(), HasSubstr("'ssao.V'"));
    EXPECT_THAT(e.what(), HasSubstr("(7, 9)"));
  }
  c.candidateNonFinite = NonFinitePolicy::kExclude;
  const ComparisonResult r = compare(t, s, c);
  EXPECT_EQ(r.nonFiniteCandidatePixels, 2u);
  EXPECT_EQ(r.validPixels, std::size_t(kW) * (kH - kSkyRows) - 2u);
  EXPECT_EQ(r.rows[0].pixels, r.validPixels);
  EXPECT_NEAR(r.rows[0].error->maxAbs, 0.0625, 1e-6);
  // NaN on sky in the candidate is no one's business: the reference has no value there.
  Image skyNan = offsetShader(t, 0.0f);
  skyNan.channel("ssao.V")[0] = std::nanf("");
  EXPECT_NO_THROW((void)compare(t, skyNan, aoConfig(t, g)));
}

TEST(Comparison, RgbChannelsCompareAsOneColourImage) {
  Image ref(16, 16), cand(16, 16);
  const char* in[3] = {"color.R", "color.G", "color.B"};
  const char* out[3] = {"mb.R", "mb.G", "mb.B"};
  for (int c = 0; c < 3; ++c) {
    ref.addChannel(in[c], 0.5f);
    cand.addChannel(out[c], c == 0 ? 0.75f : 0.5f);
  }
  ComparisonConfig c;
  c.referenceChannels = {in[0], in[1], in[2]};
  c.candidateChannels = {out[0], out[1], out[2]};
  const ComparisonResult r = compare(ref, cand, c);
  EXPECT_EQ(r.rows[0].error->samples, 3u * 256u);
  EXPECT_NEAR(r.rows[0].error->bias, 0.25 / 3.0, 1e-9);
  EXPECT_GT(*r.rows[0].flip, 0.1);  // a red shift is visible
}

TEST(Comparison, RejectsBadConfigsNamingWhatIsWrong) {
  const Image g = gbuffer(), t = truth();
  const Image s = offsetShader(t, 0.0f);
  auto message = [&](const ComparisonConfig& c, const Image& cand) -> std::string {
    try {
      (void)compare(t, cand, c);
    } catch (const Error& e) {
      return e.what();
    }
    return "no error";
  };
  ComparisonConfig c = aoConfig(t, g);
  c.candidateChannels = {"ssao.W"};
  EXPECT_THAT(message(c, s), HasSubstr("no channel 'ssao.W'"));
  c = aoConfig(t, g);
  c.candidateChannels = {"ssao.V", "ssao.V"};
  EXPECT_THAT(message(c, s), HasSubstr("1 reference channels but 2 candidate"));
  c = aoConfig(t, g);
  c.masks.push_back(Mask("tiny", 4, 4, true));
  EXPECT_THAT(message(c, s), HasSubstr("mask 'tiny' is 4x4"));
  c = aoConfig(t, g);
  c.peak = 0.0;
  EXPECT_THAT(message(c, s), HasSubstr("peak"));
  c = aoConfig(t, g);
  c.flipFill = 2.0f;
  EXPECT_THAT(message(c, s), HasSubstr("flipFill"));
  Image half(kW / 2, kH);
  half.addChannel("ssao.V", 0.5f);
  EXPECT_THAT(message(aoConfig(t, g), half), HasSubstr("48x32"));
  EXPECT_THAT(message(aoConfig(t, g), half), HasSubstr("24x32"));
  ComparisonConfig two;
  two.referenceChannels = {"ao.V", "ao.stderr"};
  EXPECT_THAT(message(two, t), HasSubstr("FLIP needs 1 or 3 channels"));
  two.metrics.flip = false;
  EXPECT_THAT(message(two, t), "no error");
}

}  // namespace
}  // namespace fxt::metrics::comparison_test
