#pragma once
// Stratified sample points: the Sobol (0, 2)-sequence with hash-based Owen scrambling
// (Burley, "Practical Hash-based Owen Scrambling", JCGT 2020). Every power-of-two prefix is
// stratified in 2D, so smooth integrands converge much faster than with independent
// points (Cycles renders the references with such a sequence too), and each scramble seed
// gives an independent, uniformly distributed point set, so the estimate stays unbiased
// and two halves with different seeds stay independent.
#include <cstdint>

#include <glm/vec2.hpp>

namespace pem::reference {

class SobolSequence2D {
 public:
  SobolSequence2D(uint32_t seed_x, uint32_t seed_y) : seed_x_(seed_x), seed_y_(seed_y) {}

  // Point i, both coordinates in [0, 1).
  glm::dvec2 point(uint32_t i) const {
    return {scramble(reverse_bits(i), seed_x_) * 0x1p-32, scramble(sobol_dimension_1(i), seed_y_) * 0x1p-32};
  }

 private:
  static uint32_t reverse_bits(uint32_t x) {
    x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
    x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
    x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
    x = ((x >> 8) & 0x00ff00ffu) | ((x & 0x00ff00ffu) << 8);
    return (x >> 16) | (x << 16);
  }

  // The second Sobol dimension: generator matrix columns v_k = v_{k-1} ^ (v_{k-1} >> 1).
  static uint32_t sobol_dimension_1(uint32_t i) {
    uint32_t result = 0;
    for (uint32_t v = 1u << 31; i != 0; i >>= 1, v ^= v >> 1)
      if (i & 1u) result ^= v;
    return result;
  }

  // Nested uniform scrambling of a 32-bit fraction: a Laine–Karras hash on its reversed bits,
  // where each output bit depends only on the bits above it.
  static uint32_t scramble(uint32_t x, uint32_t seed) {
    x = reverse_bits(x);
    x += seed;
    x ^= x * 0x6c50b47cu;
    x ^= x * 0xb82f1e52u;
    x ^= x * 0xc7afe638u;
    x ^= x * 0x8d22f6e6u;
    return reverse_bits(x);
  }

  uint32_t seed_x_, seed_y_;
};

}  // namespace pem::reference
