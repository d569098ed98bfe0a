// Deterministic synthetic images for the metrics tests: a counter-based generator (SplitMix64)
// and Box-Muller normals, so every platform draws the same numbers (std::normal_distribution
// is implementation-defined).
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/image.h"
#include "core/math.h"

namespace fxt::testing {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  // Uniform in [0, 1), 53 bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  // Standard normal (Box-Muller; one of the pair is kept, for simplicity).
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]: log is finite
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
  }

 private:
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  std::uint64_t state_;
};

// An image with one channel `name` from f(x, y).
template <typename F>
Image planeImage(int w, int h, const std::string& name, F&& f) {
  Image image(w, h);
  auto p = image.addChannel(name);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) p[image.index(x, y)] = static_cast<float>(f(x, y));
  }
  return image;
}

}  // namespace fxt::testing
