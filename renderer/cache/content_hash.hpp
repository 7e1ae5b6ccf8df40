#pragma once
// A 128-bit non-cryptographic content hash for cache keys and checksums: MurmurHash3_x64_128
// (Austin Appleby, public domain), streamed. Input blocks are read as little-endian words
// whatever the host, so a hash is the same on every run and machine, and on little-endian
// hosts it equals the reference MurmurHash3_x64_128(data, len, seed) with h1 = hi, h2 = lo.
// Not collision-resistant against an adversary; callers that must not confuse two inputs
// (the disk cache) compare the inputs themselves as well.
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>

namespace pem {

struct ContentHash {
  uint64_t hi = 0, lo = 0;
  // 32 lowercase hex digits, hi then lo, most significant digit first.
  std::string hex() const;
  bool operator==(const ContentHash&) const = default;
};

class Hasher {
 public:
  explicit Hasher(uint32_t seed = 0) : h1_(seed), h2_(seed) {}

  // Hashing is over the concatenation of all updates: how the bytes are split does not matter.
  void update(std::span<const std::byte> bytes);

  // The value's bits as little-endian bytes, so -0.0 and 0.0 (or two NaNs) hash differently.
  template <class T>
    requires(std::is_arithmetic_v<T> || std::is_enum_v<T>)
  void update_scalar(T value) {
    static_assert(sizeof(T) <= 8, "no padding bits: long double is not hashable");
    using Bits = std::conditional_t<sizeof(T) == 1, uint8_t,
                 std::conditional_t<sizeof(T) == 2, uint16_t,
                 std::conditional_t<sizeof(T) == 4, uint32_t, uint64_t>>>;
    const auto bits = std::bit_cast<Bits>(value);
    std::array<std::byte, sizeof(T)> le;
    for (size_t i = 0; i < sizeof(T); ++i) le[i] = static_cast<std::byte>((bits >> (8 * i)) & 0xffu);
    update(le);
  }

  // Length-prefixed, so ("ab", "c") and ("a", "bc") hash differently.
  void update_string(std::string_view text);

  // The hash of everything so far; the hasher may keep being updated.
  ContentHash finish() const;

 private:
  uint64_t h1_, h2_;
  uint64_t length_ = 0;
  std::array<std::byte, 16> tail_{};  // bytes of the unfinished 16-byte block
  size_t tail_size_ = 0;
};

ContentHash content_hash(std::span<const std::byte> bytes);

}  // namespace pem
