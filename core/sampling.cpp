#include "core/sampling.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>

#include "core/error.h"
#include "core/instruction_set_clones.h"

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

// ---- 16 lanes at once ----------------------------------------------------------------------
//
// The same integer arithmetic as the scalar functions, on GCC vector types (lowered to
// whatever the clone's instruction set has: one AVX-512 register, two AVX2 ones, four SSE2
// ones). Bit reversal uses shifts and masks here instead of the scalar byte tables, so it
// vectorizes; both are exact, so the bits agree. The float loops vectorize because this file
// is built with -fno-math-errno (core/CMakeLists.txt): sqrt of values known to be >= 0.
// The helpers below are always inlined into the clones, so the vector ABI note does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace fxt {

namespace detail {
// Zeros, never written; not `const` and not internal, so the lane code below must load them
// (splatLanes).
alignas(64) std::uint32_t opaqueLaneZeros[16] = {};
}  // namespace detail

namespace {

using U32x16 = std::uint32_t __attribute__((vector_size(64)));

#define FXT_LANES_INLINE [[gnu::always_inline]] inline

FXT_LANES_INLINE U32x16 loadLanes(const std::uint32_t* p) {
  U32x16 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
FXT_LANES_INLINE void storeLanes(std::uint32_t* p, const U32x16& v) { std::memcpy(p, &v, sizeof v); }

// One value in every lane, added to zeros the optimizer cannot see (a global it must read).
// Where 16 lanes are two registers (AVX2), GCC folds arithmetic on a lane-uniform vector to
// scalar code and then rebuilds the vector with 16 scalar stores and narrower loads, each load a
// failed store forward: 106 ns a batch of 16 Owen-Sobol points on an AMD EPYC (bench/README.md).
// A broadcast added to a loaded vector stays in registers on every clone.
FXT_LANES_INLINE U32x16 splatLanes(std::uint32_t value) {
  U32x16 zero;
  std::memcpy(&zero, detail::opaqueLaneZeros, sizeof zero);
  return zero + value;
}

FXT_LANES_INLINE U32x16 hash32Lanes(const U32x16& in) {
  U32x16 x = in;
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  x ^= x >> 16;
  return x;
}

FXT_LANES_INLINE U32x16 hashCombineLanes(const U32x16& seed, const U32x16& value) {
  return hash32Lanes(seed ^ (value + 0x9e3779b9u + (seed << 6) + (seed >> 2)));
}

FXT_LANES_INLINE U32x16 reverseBitsLanes(const U32x16& in) {
  U32x16 x = in;
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
  x = ((x >> 8) & 0x00ff00ffu) | ((x & 0x00ff00ffu) << 8);
  return (x >> 16) | (x << 16);
}

FXT_LANES_INLINE U32x16 laineKarrasLanes(const U32x16& in, const U32x16& seed) {
  U32x16 x = in;
  x ^= x * 0x3d20adeau;
  x += seed;
  x *= (seed >> 16) | 1u;
  x ^= x * 0x05526c56u;
  x ^= x * 0x53a22864u;
  return x;
}

FXT_LANES_INLINE U32x16 owenScrambleLanes(const U32x16& bits, const U32x16& seed) {
  return reverseBitsLanes(laineKarrasLanes(reverseBitsLanes(bits), seed));
}

// Sobol dimension 1 before its final bit reversal. Its direction numbers (polynomial x + 1)
// are v_i = v_{i-1} ^ (v_{i-1} >> 1), i.e. (1 + t)^i with bit 31 - j holding t^j, so the point
// of index x is reverse(x(1 + t)): the index's bits as a polynomial over GF(2), shifted by one.
// Since (1 + t)^(2^k) = 1 + t^(2^k), that shift is five steps, each adding the upper half of
// every block of 2^(k+1) coefficients into its lower half.
FXT_LANES_INLINE U32x16 sobolDim1Reversed(const U32x16& index) {
  U32x16 x = index;
  x ^= (x >> 1) & 0x55555555u;
  x ^= (x >> 2) & 0x33333333u;
  x ^= (x >> 4) & 0x0f0f0f0fu;
  x ^= (x >> 8) & 0x00ff00ffu;
  x ^= (x >> 16) & 0x0000ffffu;
  return x;
}

// The two dimensions from an index's scramble and the dimensions' seeds.
FXT_LANES_INLINE void owenSobol2Lanes(const U32x16& seed, const U32x16& seed0, const U32x16& seed1,
                                      const U32x16& index, SampleBits& out) {
  const U32x16 shuffled = owenScrambleLanes(index, seed);
  // owenScramble(bits, s) = reverse(laineKarras(reverse(bits), s)), and both dimensions end
  // in a bit reversal (dimension 0 is the van der Corput sequence: sobolBits(x, 0) =
  // reverse(x)), so the two reversals in a row cancel.
  storeLanes(out.u[0], reverseBitsLanes(laineKarrasLanes(shuffled, seed0)));
  storeLanes(out.u[1], reverseBitsLanes(laineKarrasLanes(sobolDim1Reversed(shuffled), seed1)));
}

FXT_LANES_INLINE void owenSobol2Lanes(const U32x16& seed, const U32x16& index, SampleBits& out) {
  owenSobol2Lanes(seed, hashCombineLanes(seed, U32x16{} + 1u), hashCombineLanes(seed, U32x16{} + 2u), index, out);
}

FXT_LANES_INLINE void random2Lanes(const U32x16& seed, const U32x16& index, SampleBits& out) {
  const U32x16 h = hashCombineLanes(seed, index);
  for (std::uint32_t dim = 0; dim < 2; ++dim) {
    storeLanes(out.u[dim], hash32Lanes(hashCombineLanes(h, U32x16{} + dim) ^ 0xa511e9b3u));
  }
}

constexpr U32x16 kIota = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15};

// Seeds and indices of a batch of a round of m samples per sequence, in registers: p / m in
// float (exact: p and m are under 2^16, and (p + 0.5) / m is at least 0.5 / m from an integer,
// far above the product's rounding).
FXT_LANES_INLINE void roundLanes(const std::uint32_t* seeds, int sequences, int first, int m, std::uint32_t done,
                                 U32x16& seed, U32x16& index) {
  using F32x16 = float __attribute__((vector_size(64)));
  using I32x16 = std::int32_t __attribute__((vector_size(64)));
  const U32x16 p = kIota + static_cast<std::uint32_t>(first);
  const F32x16 fp = __builtin_convertvector(reinterpret_cast<const I32x16&>(p), F32x16);
  const I32x16 ki = __builtin_convertvector((fp + 0.5f) * (1.0f / static_cast<float>(m)), I32x16);
  const U32x16 k = reinterpret_cast<const U32x16&>(ki);
  index = p - k * static_cast<std::uint32_t>(m) + done;
  for (int l = 0; l < kSampleLanes; ++l) seed[l] = seeds[std::min(k[l], static_cast<std::uint32_t>(sequences - 1))];
}

// Seeds and indices of a batch split at lane `split` between two sequences, in registers.
FXT_LANES_INLINE void splitLanes(std::uint32_t seedA, std::uint32_t firstA, std::uint32_t seedB,
                                 std::uint32_t firstB, int split, U32x16& seed, U32x16& index) {
  const U32x16 inA = kIota < static_cast<std::uint32_t>(split);  // all ones where true
  seed = (inA & splatLanes(seedA)) | (~inA & splatLanes(seedB));
  index = (inA & (kIota + firstA)) | (~inA & (kIota - static_cast<std::uint32_t>(split) + firstB));
}

}  // namespace

FXT_INSTRUCTION_SET_CLONES
void owenSobol2(const SampleLanes& lanes, SampleBits& out) {
  owenSobol2Lanes(loadLanes(lanes.seed), loadLanes(lanes.index), out);
}

FXT_INSTRUCTION_SET_CLONES
void owenSobol2(std::uint32_t seed, std::uint32_t first, SampleBits& out) {
  owenSobol2Lanes(splatLanes(seed), splatLanes(hashCombine(seed, 1u)), splatLanes(hashCombine(seed, 2u)),
                  kIota + first, out);
}

FXT_INSTRUCTION_SET_CLONES
void owenSobol2(std::uint32_t seedA, std::uint32_t firstA, std::uint32_t seedB, std::uint32_t firstB, int split,
                SampleBits& out) {
  U32x16 seed, index;
  splitLanes(seedA, firstA, seedB, firstB, split, seed, index);
  owenSobol2Lanes(seed, index, out);
}

FXT_INSTRUCTION_SET_CLONES
void random2(std::uint32_t seedA, std::uint32_t firstA, std::uint32_t seedB, std::uint32_t firstB, int split,
             SampleBits& out) {
  U32x16 seed, index;
  splitLanes(seedA, firstA, seedB, firstB, split, seed, index);
  random2Lanes(seed, index, out);
}

FXT_INSTRUCTION_SET_CLONES
void owenSobol2(const std::uint32_t* seeds, int sequences, int first, int m, std::uint32_t done, SampleBits& out) {
  U32x16 seed, index;
  roundLanes(seeds, sequences, first, m, done, seed, index);
  owenSobol2Lanes(seed, index, out);
}

FXT_INSTRUCTION_SET_CLONES
void random2(const std::uint32_t* seeds, int sequences, int first, int m, std::uint32_t done, SampleBits& out) {
  U32x16 seed, index;
  roundLanes(seeds, sequences, first, m, done, seed, index);
  random2Lanes(seed, index, out);
}

FXT_INSTRUCTION_SET_CLONES
void random2(const SampleLanes& lanes, SampleBits& out) {
  random2Lanes(loadLanes(lanes.seed), loadLanes(lanes.index), out);
}

FXT_INSTRUCTION_SET_CLONES
void random2(std::uint32_t seed, std::uint32_t first, SampleBits& out) {
  random2Lanes(splatLanes(seed), kIota + first, out);
}

namespace {

constexpr float kHalfPiF = 1.57079632679489661923f;

// A 32-bit fraction as a float, rounded once: through int (AVX2 converts signed ints only),
// the dropped low bit added back (it matters where the fraction is tiny).
FXT_LANES_INLINE float toUnitFloat(std::uint32_t bits) {
  return static_cast<float>(static_cast<std::int32_t>(bits >> 1)) * 0x1p-31f +
         static_cast<float>(static_cast<std::int32_t>(bits & 1u)) * 0x1p-32f;
}

// sin and cos of t in [0, pi/2) by their Taylor series to t^11 and t^12: both truncation
// errors are under 1e-7 there, below float rounding. (A loop of libm calls would not
// vectorize; this does.)
FXT_LANES_INLINE void sinCosQuarter(float t, float& s, float& c) {
  const float t2 = t * t;
  s = t * (1.0f + t2 * (-1.0f / 6 + t2 * (1.0f / 120 + t2 * (-1.0f / 5040 + t2 * (1.0f / 362880 + t2 * (-1.0f / 39916800))))));
  c = 1.0f + t2 * (-0.5f + t2 * (1.0f / 24 + t2 * (-1.0f / 720 + t2 * (1.0f / 40320 + t2 * (-1.0f / 3628800 + t2 * (1.0f / 479001600))))));
}

// The unit circle at angle 2 pi u for a 32-bit fraction u: the top two bits q pick the
// quadrant, the rest is the angle t within it. Turning (cos t, sin t) by q quarter turns swaps
// the pair when q is odd and flips signs; done on the bits, so the loop has no branches.
FXT_LANES_INLINE void unitCircleBits(std::uint32_t u, float& x, float& y) {
  const std::uint32_t q = u >> 30;
  float s, c;
  sinCosQuarter(toUnitFloat(u << 2) * kHalfPiF, s, c);
  const std::uint32_t odd = 0u - (q & 1u);
  const std::uint32_t sb = std::bit_cast<std::uint32_t>(s), cb = std::bit_cast<std::uint32_t>(c);
  x = std::bit_cast<float>(((sb & odd) | (cb & ~odd)) ^ (((q ^ (q >> 1)) & 1u) << 31));
  y = std::bit_cast<float>(((cb & odd) | (sb & ~odd)) ^ ((q >> 1) << 31));
}

template <HemisphereMap kMap>
FXT_LANES_INLINE void mapLanes(const SampleBits& points, float* lx, float* ly, float* lz) {
  for (int l = 0; l < kSampleLanes; ++l) {
    // u and 1 - u, each from the bits (1 - u from the complement: no cancellation near 1).
    const std::uint32_t bits = points.u[0][l];
    const float u = toUnitFloat(bits);
    const float oneMinusU = toUnitFloat(~bits) + 0x1p-32f;  // (~bits + 1) 2^-32
    // Cosine (Malley): uniform on the disk, lifted. Uniform: z uniform (Archimedes).
    const float r = kMap == HemisphereMap::Cosine ? std::sqrt(u) : std::sqrt(oneMinusU * (1.0f + u));
    const float z = kMap == HemisphereMap::Cosine ? std::sqrt(oneMinusU) : u;
    float cx, cy;
    unitCircleBits(points.u[1][l], cx, cy);
    lx[l] = r * cx;
    ly[l] = r * cy;
    lz[l] = z;
  }
}

}  // namespace

FXT_INSTRUCTION_SET_CLONES
void hemisphereDirections(HemisphereMap map, const SampleBits& points, const glm::mat3& basis,
                          DirectionLanes& out) {
  alignas(64) float lx[kSampleLanes], ly[kSampleLanes], lz[kSampleLanes];
  if (map == HemisphereMap::Cosine) {
    mapLanes<HemisphereMap::Cosine>(points, lx, ly, lz);
  } else {
    mapLanes<HemisphereMap::Uniform>(points, lx, ly, lz);
  }
  const glm::mat3 m = basis;  // a local copy: `out` cannot alias it
  for (int l = 0; l < kSampleLanes; ++l) {
    out.x[l] = m[0][0] * lx[l] + m[1][0] * ly[l] + m[2][0] * lz[l];
    out.y[l] = m[0][1] * lx[l] + m[1][1] * ly[l] + m[2][1] * lz[l];
    out.z[l] = m[0][2] * lx[l] + m[1][2] * ly[l] + m[2][2] * lz[l];
  }
}

}  // namespace fxt
