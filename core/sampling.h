// Sample sequences for the ground-truth estimators: Owen-scrambled Sobol points (hash-based
// nested uniform scrambling, Burley 2020, "Practical Hash-based Owen Scrambling", JCGT 9(4)),
// independent uniform random numbers as the baseline, and hashing to decorrelate pixels; one
// sample at a time, or 16 lanes at once for the estimators' hot loops (bit-identical).
#pragma once

#include <cstdint>

#include "core/math.h"

namespace fxt {

// Well-mixed 32/64-bit hashes (integer finalizers), for seeds and decorrelation.
std::uint32_t hash32(std::uint32_t x);
std::uint32_t hashCombine(std::uint32_t seed, std::uint32_t value);

// Number of Sobol dimensions this implementation provides (Joe & Kuo 2008 direction numbers).
inline constexpr int kSobolDimensions = 5;

// The unscrambled Sobol point `index` in dimension `dim`, as a 32-bit fixed-point fraction.
std::uint32_t sobolBits(std::uint32_t index, int dim);

// Owen-scrambled Sobol: the index is shuffled by a nested uniform scramble (so different seeds
// see different, still stratified, subsequences) and each dimension's bits are Owen-scrambled
// with its own seed. Every (seed) gives an independent randomization of the same point set.
class OwenSobolSequence {
 public:
  explicit OwenSobolSequence(std::uint32_t seed) : seed_(seed) {}
  // Sample `index` in dimension `dim` (< kSobolDimensions), in [0, 1).
  [[nodiscard]] double sample(std::uint32_t index, int dim) const;
  [[nodiscard]] dvec2 sample2(std::uint32_t index, int firstDim = 0) const {
    return {sample(index, firstDim), sample(index, firstDim + 1)};
  }

 private:
  std::uint32_t seed_;
};

// Independent uniform numbers: a counter-based hash of (seed, index, dim), so any sample can
// be drawn in any order and the result does not depend on scheduling.
class RandomSequence {
 public:
  explicit RandomSequence(std::uint32_t seed) : seed_(seed) {}
  [[nodiscard]] double sample(std::uint32_t index, int dim) const;
  [[nodiscard]] dvec2 sample2(std::uint32_t index, int firstDim = 0) const {
    return {sample(index, firstDim), sample(index, firstDim + 1)};
  }

 private:
  std::uint32_t seed_;
};

// Nested uniform scramble of a 32-bit fraction (an Owen scramble, Burley's hash variant).
std::uint32_t owenScramble(std::uint32_t bits, std::uint32_t seed);

// Directions on the hemisphere around +z, from a point of the unit square.
// Cosine-weighted (pdf cos(theta)/pi, Malley's method: uniform on the disk, lifted).
dvec3 cosineHemisphere(dvec2 u);
// Uniform over the solid angle (pdf 1/(2 pi)).
dvec3 uniformHemisphere(dvec2 u);

// An orthonormal basis with `n` as its z axis (Duff et al. 2017, "Building an Orthonormal
// Basis, Revisited"): columns are t, b, n.
glm::dmat3 basisAround(const dvec3& n);

// 16 samples at once, each lane its own sequence (seed) and sample index, so one batch can
// span several replicates of a point. The batch functions are compiled for AVX-512, AVX2 and
// plain x86-64 and picked at run time; the integer results are those of the scalar classes
// above, bit for bit.
inline constexpr int kSampleLanes = 16;
struct SampleLanes {
  alignas(64) std::uint32_t seed[kSampleLanes];   // the lane's sequence seed
  alignas(64) std::uint32_t index[kSampleLanes];  // the lane's sample index
};
// Dimensions 0 and 1 as 32-bit fractions (u = bits * 2^-32): bits[0][l] * 2^-32 is
// OwenSobolSequence(seed[l]).sample(index[l], 0), and likewise RandomSequence.
struct SampleBits {
  alignas(64) std::uint32_t u[2][kSampleLanes];
};
void owenSobol2(const SampleLanes& lanes, SampleBits& out);
void random2(const SampleLanes& lanes, SampleBits& out);
// The same for the 16 consecutive samples [first, first + 16) of one sequence: no per-lane
// input to write and read back, the estimators' common case.
void owenSobol2(std::uint32_t seed, std::uint32_t first, SampleBits& out);
void random2(std::uint32_t seed, std::uint32_t first, SampleBits& out);
// A batch of a round that takes samples [done, done + m) from each sequence of `seeds` in
// turn: lane l is sample done + p % m of sequence seeds[p / m], p = first + l (m < 2^16,
// p / m < seeds.size() for the lanes used; lanes past the end repeat the last sequence).
void owenSobol2(const std::uint32_t* seeds, int sequences, int first, int m, std::uint32_t done, SampleBits& out);
void random2(const std::uint32_t* seeds, int sequences, int first, int m, std::uint32_t done, SampleBits& out);
// Lanes [0, split) are samples [firstA, ...) of sequence seedA, the rest samples [firstB, ...)
// of seedB: a batch that runs from the end of one replicate into the next.
void owenSobol2(std::uint32_t seedA, std::uint32_t firstA, std::uint32_t seedB, std::uint32_t firstB, int split,
                SampleBits& out);
void random2(std::uint32_t seedA, std::uint32_t firstA, std::uint32_t seedB, std::uint32_t firstB, int split,
             SampleBits& out);

enum class HemisphereMap { Cosine, Uniform };  // cosineHemisphere / uniformHemisphere
// Unit directions, in float, of the lanes' points mapped to the hemisphere and turned into the
// frame `basis` (columns t, b, n: basisAround's). Within 3e-7 of the scalar maps in double.
struct DirectionLanes {
  alignas(64) float x[kSampleLanes];
  alignas(64) float y[kSampleLanes];
  alignas(64) float z[kSampleLanes];
};
void hemisphereDirections(HemisphereMap map, const SampleBits& points, const glm::mat3& basis,
                          DirectionLanes& out);

}  // namespace fxt
