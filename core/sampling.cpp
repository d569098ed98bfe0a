#include "core/sampling.h"

#include <array>

#include "core/error.h"

namespace fxt {

std::uint32_t hash32(std::uint32_t x) {
  // A 32-bit integer finalizer with good avalanche (the "lowbias32" constants).
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  x ^= x >> 16;
  return x;
}

std::uint32_t hashCombine(std::uint32_t seed, std::uint32_t value) {
  return hash32(seed ^ (value + 0x9e3779b9u + (seed << 6) + (seed >> 2)));
}

namespace {

// Direction numbers for dimensions 1..4 from the primitive polynomials and initial m_k of
// Joe & Kuo (2008), "Constructing Sobol sequences with better two-dimensional projections"
// (new-joe-kuo-6.21201, its first entries). Dimension 0 is the van der Corput sequence.
struct SobolPolynomial {
  int degree;
  std::uint32_t coefficients;  // a, the inner coefficients
  std::array<std::uint32_t, 4> m;
};
constexpr std::array<SobolPolynomial, 4> kPolynomials{{
    {1, 0, {1, 0, 0, 0}},
    {2, 1, {1, 3, 0, 0}},
    {3, 1, {1, 3, 1, 0}},
    {3, 2, {1, 1, 1, 0}},
}};

using DirectionTable = std::array<std::array<std::uint32_t, 32>, kSobolDimensions>;

DirectionTable makeDirections() {
  DirectionTable v{};
  for (int i = 0; i < 32; ++i) v[0][static_cast<std::size_t>(i)] = 1u << (31 - i);
  for (int d = 1; d < kSobolDimensions; ++d) {
    const SobolPolynomial& p = kPolynomials[static_cast<std::size_t>(d - 1)];
    auto& dir = v[static_cast<std::size_t>(d)];
    const int s = p.degree;
    for (int i = 0; i < s; ++i) dir[static_cast<std::size_t>(i)] = p.m[static_cast<std::size_t>(i)] << (31 - i);
    for (int i = s; i < 32; ++i) {
      std::uint32_t x = dir[static_cast<std::size_t>(i - s)] ^ (dir[static_cast<std::size_t>(i - s)] >> s);
      for (int k = 1; k < s; ++k) {
        if ((p.coefficients >> (s - 1 - k)) & 1u) x ^= dir[static_cast<std::size_t>(i - k)];
      }
      dir[static_cast<std::size_t>(i)] = x;
    }
  }
  return v;
}

const DirectionTable kDirections = makeDirections();

// The generator matrix applied a byte at a time: x = T[0][b0] ^ T[1][b1] ^ T[2][b2] ^ T[3][b3].
// Scrambled indices use all 32 bits, so a bit loop would always run 32 times.
using ByteTables = std::array<std::array<std::array<std::uint32_t, 256>, 4>, kSobolDimensions>;

ByteTables makeByteTables() {
  ByteTables t{};
  for (int d = 0; d < kSobolDimensions; ++d) {
    for (int byte = 0; byte < 4; ++byte) {
      for (std::uint32_t value = 0; value < 256; ++value) {
        std::uint32_t x = 0;
        for (int bit = 0; bit < 8; ++bit) {
          if (value & (1u << bit)) x ^= kDirections[static_cast<std::size_t>(d)][static_cast<std::size_t>(byte * 8 + bit)];
        }
        t[static_cast<std::size_t>(d)][static_cast<std::size_t>(byte)][value] = x;
      }
    }
  }
  return t;
}

const ByteTables kByteTables = makeByteTables();

constexpr std::array<std::uint8_t, 256> makeByteReversal() {
  std::array<std::uint8_t, 256> r{};
  for (unsigned v = 0; v < 256; ++v) {
    unsigned x = 0;
    for (int b = 0; b < 8; ++b) x |= ((v >> b) & 1u) << (7 - b);
    r[v] = static_cast<std::uint8_t>(x);
  }
  return r;
}
constexpr auto kByteReversal = makeByteReversal();

// Reverse each byte by table, then the byte order: on the hot path of every sample.
std::uint32_t reverseBits(std::uint32_t x) {
  const std::uint32_t bytes = static_cast<std::uint32_t>(kByteReversal[x & 0xffu]) |
                              static_cast<std::uint32_t>(kByteReversal[(x >> 8) & 0xffu]) << 8 |
                              static_cast<std::uint32_t>(kByteReversal[(x >> 16) & 0xffu]) << 16 |
                              static_cast<std::uint32_t>(kByteReversal[x >> 24]) << 24;
  return __builtin_bswap32(bytes);
}

// Burley's hash-based Laine-Karras permutation (the improved constants of the paper's
// follow-up): each bit is flipped depending only on the bits below it, i.e. an Owen scramble
// of the reversed value.
std::uint32_t laineKarrasPermutation(std::uint32_t x, std::uint32_t seed) {
  x ^= x * 0x3d20adeau;
  x += seed;
  x *= (seed >> 16) | 1u;
  x ^= x * 0x05526c56u;
  x ^= x * 0x53a22864u;
  return x;
}

constexpr double kToUnit = 1.0 / 4294967296.0;  // 2^-32

}  // namespace

std::uint32_t sobolBits(std::uint32_t index, int dim) {
  FXT_CHECK(dim >= 0 && dim < kSobolDimensions);
  const auto& t = kByteTables[static_cast<std::size_t>(dim)];
  return t[0][index & 0xffu] ^ t[1][(index >> 8) & 0xffu] ^ t[2][(index >> 16) & 0xffu] ^
         t[3][index >> 24];
}

std::uint32_t owenScramble(std::uint32_t bits, std::uint32_t seed) {
  return reverseBits(laineKarrasPermutation(reverseBits(bits), seed));
}

double OwenSobolSequence::sample(std::uint32_t index, int dim) const {
  const std::uint32_t shuffled = owenScramble(index, seed_);
  const std::uint32_t bits = sobolBits(shuffled, dim);
  return owenScramble(bits, hashCombine(seed_, static_cast<std::uint32_t>(dim) + 1u)) * kToUnit;
}

double RandomSequence::sample(std::uint32_t index, int dim) const {
  const std::uint32_t h =
      hash32(hashCombine(hashCombine(seed_, index), static_cast<std::uint32_t>(dim)) ^ 0xa511e9b3u);
  return h * kToUnit;
}

namespace {
// The azimuth in float: a 1e-7 direction error is below what Embree's float rays resolve,
// and sincosf costs a third of the double version on the hot path.
dvec2 unitCircle(double u) {
  const float phi = static_cast<float>(2.0 * kPi * u);
  return {std::cos(phi), std::sin(phi)};
}
}  // namespace

dvec3 cosineHemisphere(dvec2 u) {
  const double r = std::sqrt(u.x);
  const dvec2 c = unitCircle(u.y);
  return {r * c.x, r * c.y, std::sqrt(std::max(0.0, 1.0 - u.x))};
}

dvec3 uniformHemisphere(dvec2 u) {
  const double z = u.x;
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  const dvec2 c = unitCircle(u.y);
  return {r * c.x, r * c.y, z};
}

glm::dmat3 basisAround(const dvec3& n) {
  const double sign = std::copysign(1.0, n.z);
  const double a = -1.0 / (sign + n.z);
  const double b = n.x * n.y * a;
  const dvec3 t(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x);
  const dvec3 bt(b, sign + n.y * n.y * a, -n.y);
  return {t, bt, n};
}

}  // namespace fxt
