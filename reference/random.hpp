#pragma once
// PCG32 (O'Neill 2014): a small, fast generator whose stream is fixed by its seed, so each
// pixel's samples (the scrambles of its sample sequences) depend only on (seed, pixel,
// half) and never on thread scheduling.
#include <cstdint>

namespace pem::reference {

class Pcg32 {
 public:
  // Every input word is mixed in (SplitMix64 finaliser), so neighbouring pixels get
  // unrelated streams.
  Pcg32(uint64_t seed, uint64_t pixel, uint64_t stream) {
    state_ = mix(mix(mix(seed) ^ pixel) ^ stream);
    increment_ = (mix(state_) << 1) | 1u;
    next();
  }

  uint32_t next() {
    const uint64_t old = state_;
    state_ = old * 6364136223846793005ull + increment_;
    const auto shifted = uint32_t(((old >> 18u) ^ old) >> 27u);
    const auto rotation = uint32_t(old >> 59u);
    return (shifted >> rotation) | (shifted << ((32u - rotation) & 31u));
  }

 private:
  static uint64_t mix(uint64_t z) {
    z += 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }

  uint64_t state_ = 0;
  uint64_t increment_ = 1;
};

}  // namespace pem::reference
