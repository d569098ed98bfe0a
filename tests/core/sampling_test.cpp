#include "core/sampling.h"

#include <gtest/gtest.h>

#include <iostream>
#include <set>
#include <vector>

namespace fxt::sampling_test {
namespace {

// Every elementary interval of area 2^-m (2^a x 2^(m-a) cells) holds exactly one of the
// first 2^m points: the (0, m, 2)-net property of Sobol dimensions 0 and 1.
template <typename Point>
void expectNet(int m, Point point) {
  const int n = 1 << m;
  for (int a = 0; a <= m; ++a) {
    std::vector<int> counts(static_cast<std::size_t>(n), 0);
    for (int i = 0; i < n; ++i) {
      const dvec2 p = point(static_cast<std::uint32_t>(i));
      const int cx = static_cast<int>(p.x * (1 << a));
      const int cy = static_cast<int>(p.y * (1 << (m - a)));
      ++counts[static_cast<std::size_t>(cx * (1 << (m - a)) + cy)];
    }
    for (int c : counts) ASSERT_EQ(c, 1) << "m=" << m << " a=" << a;
  }
}

TEST(Sobol, FirstTwoDimensionsAreKnownValues) {
  const double kScale = 1.0 / 4294967296.0;
  const double d0[] = {0.0, 0.5, 0.25, 0.75, 0.125};
  const double d1[] = {0.0, 0.5, 0.75, 0.25, 0.625};  // natural (not Gray-code) order
  for (std::uint32_t i = 0; i < 5; ++i) {
    EXPECT_EQ(sobolBits(i, 0) * kScale, d0[i]) << i;
    EXPECT_EQ(sobolBits(i, 1) * kScale, d1[i]) << i;
  }
}

TEST(Sobol, HigherDimensionsStartWithJoeKuosDirectionNumbers) {
  // Point 2^(k-1) of a dimension is its direction number v_k = m_k / 2^k. Joe and Kuo's table
  // (new-joe-kuo-6.21201): dimension 3 (s = 2, a = 1): m = 1, 3, then m_3 = 2 m_2 ^ 4 m_1 ^ m_1
  // = 3; dimension 4 (s = 3, a = 1): m = 1, 3, 1; dimension 5 (s = 3, a = 2): m = 1, 1, 1.
  const double kScale = 1.0 / 4294967296.0;
  const double v[3][3] = {{0.5, 0.75, 0.375}, {0.5, 0.75, 0.125}, {0.5, 0.25, 0.125}};
  for (int d = 2; d < 5 && d < kSobolDimensions; ++d) {
    for (int k = 0; k < 3; ++k) EXPECT_EQ(sobolBits(1u << k, d) * kScale, v[d - 2][k]) << "dimension " << d << " point " << (1 << k);
  }
}

TEST(Sobol, EveryDimensionStratifiesAndPairsFormNets) {
  const double kScale = 1.0 / 4294967296.0;
  for (int d = 0; d < kSobolDimensions; ++d) {
    std::set<std::uint32_t> cells;
    for (std::uint32_t i = 0; i < 256; ++i) cells.insert(sobolBits(i, d) >> 24);
    EXPECT_EQ(cells.size(), 256u) << "dimension " << d;
  }
  expectNet(8, [&](std::uint32_t i) { return dvec2(sobolBits(i, 0) * kScale, sobolBits(i, 1) * kScale); });
}

TEST(OwenSobol, ScramblingKeepsTheNetAndChangesThePoints) {
  for (std::uint32_t seed : {1u, 77u, 123456u}) {
    const OwenSobolSequence seq(seed);
    expectNet(8, [&](std::uint32_t i) { return seq.sample2(i); });
  }
  const OwenSobolSequence a(1), b(2);
  int same = 0;
  for (std::uint32_t i = 0; i < 64; ++i) same += a.sample(i, 0) == b.sample(i, 0);
  EXPECT_LT(same, 3);
}

TEST(OwenSobol, IsUnbiasedOverScrambles) {
  // The mean of x*y over one scrambled 16-point net, averaged over many seeds, is 1/4.
  double sum = 0.0;
  const int seeds = 4000;
  for (int s = 0; s < seeds; ++s) {
    const OwenSobolSequence seq(static_cast<std::uint32_t>(s));
    double m = 0.0;
    for (std::uint32_t i = 0; i < 16; ++i) {
      const dvec2 p = seq.sample2(i);
      m += p.x * p.y;
    }
    sum += m / 16.0;
  }
  EXPECT_NEAR(sum / seeds, 0.25, 2e-3);
}

TEST(RandomSequence, IsUniformAndDeterministic) {
  const RandomSequence r(9);
  double mean = 0.0;
  for (std::uint32_t i = 0; i < 100000; ++i) mean += r.sample(i, 0);
  EXPECT_NEAR(mean / 100000, 0.5, 3e-3);
  EXPECT_EQ(r.sample(17, 1), RandomSequence(9).sample(17, 1));
}

TEST(Hemisphere, CosineSamplesHaveTheRightMoments) {
  // E[cos] under pdf cos/pi is 2/3; under the uniform pdf 1/(2 pi) it is 1/2.
  const OwenSobolSequence seq(3);
  double cosMean = 0.0, uniMean = 0.0;
  const int n = 1 << 14;
  for (int i = 0; i < n; ++i) {
    const dvec2 u = seq.sample2(static_cast<std::uint32_t>(i));
    const dvec3 c = cosineHemisphere(u);
    EXPECT_NEAR(glm::length(c), 1.0, 1e-7);  // the azimuth is computed in float
    cosMean += c.z;
    uniMean += uniformHemisphere(u).z;
  }
  EXPECT_NEAR(cosMean / n, 2.0 / 3.0, 1e-4);
  EXPECT_NEAR(uniMean / n, 0.5, 1e-4);
}

// Lanes from many sequences and indices, including indices past 2^16 and the top bit.
SampleLanes mixedLanes(std::uint32_t batch) {
  SampleLanes lanes;
  for (int l = 0; l < kSampleLanes; ++l) {
    const auto k = static_cast<std::uint32_t>(l);
    lanes.seed[l] = hash32(batch * 31u + k / 4u);  // four lanes per sequence
    lanes.index[l] = batch % 3 == 0 ? batch * 16u + k : hash32(batch ^ (k << 20));
  }
  return lanes;
}

TEST(SampleLanes, OwenSobolBatchIsTheScalarSequenceBitForBit) {
  for (std::uint32_t batch = 0; batch < 2000; ++batch) {
    const SampleLanes lanes = mixedLanes(batch);
    SampleBits bits;
    owenSobol2(lanes, bits);
    for (int l = 0; l < kSampleLanes; ++l) {
      const OwenSobolSequence seq(lanes.seed[l]);
      ASSERT_EQ(bits.u[0][l], seq.sample(lanes.index[l], 0) * 4294967296.0) << batch << " " << l;
      ASSERT_EQ(bits.u[1][l], seq.sample(lanes.index[l], 1) * 4294967296.0) << batch << " " << l;
    }
  }
}

TEST(SampleLanes, ConsecutiveBatchesAreTheLaneBatches) {
  for (std::uint32_t first : {0u, 16u, 496u, 65520u, 0xfffffff0u}) {
    SampleLanes lanes;
    for (int l = 0; l < kSampleLanes; ++l) lanes.seed[l] = 77u, lanes.index[l] = first + static_cast<std::uint32_t>(l);
    SampleBits a, b, c, d;
    owenSobol2(lanes, a);
    owenSobol2(77u, first, b);
    random2(lanes, c);
    random2(77u, first, d);
    for (int l = 0; l < kSampleLanes; ++l) {
      for (int dim = 0; dim < 2; ++dim) {
        EXPECT_EQ(a.u[dim][l], b.u[dim][l]);
        EXPECT_EQ(c.u[dim][l], d.u[dim][l]);
      }
    }
  }
}

TEST(SampleLanes, SplitBatchesAreTheLaneBatches) {
  for (int split : {1, 5, 15}) {
    SampleLanes lanes;
    for (int l = 0; l < kSampleLanes; ++l) {
      lanes.seed[l] = l < split ? 11u : 12u;
      lanes.index[l] = l < split ? 40u + static_cast<std::uint32_t>(l) : 7u + static_cast<std::uint32_t>(l - split);
    }
    SampleBits a, b, c, d;
    owenSobol2(lanes, a);
    owenSobol2(11u, 40u, 12u, 7u, split, b);
    random2(lanes, c);
    random2(11u, 40u, 12u, 7u, split, d);
    for (int l = 0; l < kSampleLanes; ++l) {
      for (int dim = 0; dim < 2; ++dim) {
        EXPECT_EQ(a.u[dim][l], b.u[dim][l]) << split << " " << l;
        EXPECT_EQ(c.u[dim][l], d.u[dim][l]) << split << " " << l;
      }
    }
  }
}

TEST(SampleLanes, RoundBatchesAreTheLaneBatches) {
  // Every batch of rounds of m samples per sequence, for the m the estimators use and odd ones.
  const std::uint32_t seeds[16] = {3, 1, 4, 1, 5, 9, 2, 6, 5, 3, 5, 8, 9, 7, 9, 3};
  for (int m : {1, 3, 5, 6, 7, 12, 14, 24}) {
    for (std::uint32_t done : {0u, 7u, 96u}) {
      for (int first = 0; first < 16 * m; first += 16) {
        SampleLanes lanes{};
        for (int l = 0; l < kSampleLanes && first + l < 16 * m; ++l) {
          const int p = first + l;
          lanes.seed[l] = seeds[p / m];
          lanes.index[l] = done + static_cast<std::uint32_t>(p % m);
        }
        SampleBits a, b, c, d;
        owenSobol2(lanes, a);
        owenSobol2(seeds, 16, first, m, done, b);
        random2(lanes, c);
        random2(seeds, 16, first, m, done, d);
        for (int l = 0; l < kSampleLanes && first + l < 16 * m; ++l) {
          for (int dim = 0; dim < 2; ++dim) {
            ASSERT_EQ(a.u[dim][l], b.u[dim][l]) << m << " " << done << " " << first << " " << l;
            ASSERT_EQ(c.u[dim][l], d.u[dim][l]);
          }
        }
      }
    }
  }
}

TEST(SampleLanes, RandomBatchIsTheScalarSequenceBitForBit) {
  for (std::uint32_t batch = 0; batch < 2000; ++batch) {
    const SampleLanes lanes = mixedLanes(batch);
    SampleBits bits;
    random2(lanes, bits);
    for (int l = 0; l < kSampleLanes; ++l) {
      const RandomSequence seq(lanes.seed[l]);
      ASSERT_EQ(bits.u[0][l], seq.sample(lanes.index[l], 0) * 4294967296.0);
      ASSERT_EQ(bits.u[1][l], seq.sample(lanes.index[l], 1) * 4294967296.0);
    }
  }
}

// The two hemisphere maps in double throughout (the scalar functions take the azimuth in float).
dvec3 hemisphereInDouble(HemisphereMap map, dvec2 u) {
  const double phi = 2.0 * kPi * u.y;
  const double z = map == HemisphereMap::Cosine ? std::sqrt(1.0 - u.x) : u.x;
  const double r = map == HemisphereMap::Cosine ? std::sqrt(u.x) : std::sqrt(1.0 - u.x * u.x);
  return {r * std::cos(phi), r * std::sin(phi), z};
}

TEST(SampleLanes, DirectionsMatchTheMapsInTheBasis) {
  // Float directions against the maps in double: within 3e-7 (float rounding), unit length,
  // in the hemisphere of the basis' normal. Includes the extremes of both coordinates.
  const dvec3 n = glm::normalize(dvec3(0.3, -0.5, 0.8));
  const glm::dmat3 basis = basisAround(n);
  double worst = 0.0;
  for (HemisphereMap map : {HemisphereMap::Cosine, HemisphereMap::Uniform}) {
    for (std::uint32_t batch = 0; batch < 3000; ++batch) {
      SampleBits bits;
      for (int l = 0; l < kSampleLanes; ++l) {
        const auto k = static_cast<std::uint32_t>(l);
        bits.u[0][l] = batch == 0 ? (k < 8 ? k * 0x1fffffffu : ~0u - k) : hash32(batch * 16u + k);
        bits.u[1][l] = batch == 1 ? k << 28 | k : hash32(~(batch * 16u + k));
      }
      DirectionLanes d;
      hemisphereDirections(map, bits, glm::mat3(basis), d);
      for (int l = 0; l < kSampleLanes; ++l) {
        const dvec2 u(bits.u[0][l] / 4294967296.0, bits.u[1][l] / 4294967296.0);
        const dvec3 expected = basis * hemisphereInDouble(map, u);
        const dvec3 got(d.x[l], d.y[l], d.z[l]);
        worst = std::max(worst, glm::length(got - expected));
        ASSERT_NEAR(glm::length(got - expected), 0.0, 3e-7) << "batch " << batch << " lane " << l;
        ASSERT_NEAR(glm::length(got), 1.0, 3e-7);
        ASSERT_GE(glm::dot(got, n), -1e-7);
      }
    }
  }
  std::cout << "[ measured ] largest float direction error " << worst << "\n";
}

TEST(Basis, IsOrthonormalWithNormalAsZ) {
  for (const dvec3 n : {dvec3(0, 0, 1), dvec3(0, 0, -1), glm::normalize(dvec3(1, 2, 3)),
                        glm::normalize(dvec3(-1e-9, 1, 0))}) {
    const glm::dmat3 b = basisAround(n);
    EXPECT_NEAR(glm::dot(b[0], b[1]), 0.0, 1e-12);
    EXPECT_NEAR(glm::dot(b[0], n), 0.0, 1e-12);
    EXPECT_NEAR(glm::length(b[0]), 1.0, 1e-12);
    EXPECT_NEAR(glm::length(b[1]), 1.0, 1e-12);
    EXPECT_EQ(b[2], n);
  }
}

}  // namespace
}  // namespace fxt::sampling_test
