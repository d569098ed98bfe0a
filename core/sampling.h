// Sample sequences for the ground-truth estimators: Owen-scrambled Sobol points (hash-based
// nested uniform scrambling, Burley 2020, "Practical Hash-based Owen Scrambling", JCGT 9(4)),
// independent uniform random numbers as the baseline, and hashing to decorrelate pixels.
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

}  // namespace fxt
