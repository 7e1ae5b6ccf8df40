#include "cache/content_hash.hpp"

#include <algorithm>

namespace pem {
namespace {

constexpr uint64_t kC1 = 0x87c37b91114253d5ull;
constexpr uint64_t kC2 = 0x4cf5ad432745937full;

uint64_t load_le64(const std::byte* p) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | std::to_integer<uint64_t>(p[i]);
  return v;
}

uint64_t mix_k1(uint64_t k1) { return std::rotl(k1 * kC1, 31) * kC2; }
uint64_t mix_k2(uint64_t k2) { return std::rotl(k2 * kC2, 33) * kC1; }

uint64_t fmix64(uint64_t k) {
  k ^= k >> 33;
  k *= 0xff51afd7ed558ccdull;
  k ^= k >> 33;
  k *= 0xc4ceb9fe1a85ec53ull;
  k ^= k >> 33;
  return k;
}

void mix_block(uint64_t& h1, uint64_t& h2, const std::byte* block) {
  h1 ^= mix_k1(load_le64(block));
  h1 = std::rotl(h1, 27) + h2;
  h1 = h1 * 5 + 0x52dce729;
  h2 ^= mix_k2(load_le64(block + 8));
  h2 = std::rotl(h2, 31) + h1;
  h2 = h2 * 5 + 0x38495ab5;
}

}  // namespace

std::string ContentHash::hex() const {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string out(32, '0');
  for (int i = 0; i < 16; ++i) {
    out[size_t(15 - i)] = kDigits[(hi >> (4 * i)) & 0xf];
    out[size_t(31 - i)] = kDigits[(lo >> (4 * i)) & 0xf];
  }
  return out;
}

void Hasher::update(std::span<const std::byte> bytes) {
  length_ += bytes.size();
  if (tail_size_ > 0) {
    const size_t take = std::min(bytes.size(), tail_.size() - tail_size_);
    std::copy_n(bytes.begin(), take, tail_.begin() + tail_size_);
    tail_size_ += take;
    bytes = bytes.subspan(take);
    if (tail_size_ < tail_.size()) return;
    mix_block(h1_, h2_, tail_.data());
    tail_size_ = 0;
  }
  for (; bytes.size() >= 16; bytes = bytes.subspan(16)) mix_block(h1_, h2_, bytes.data());
  std::copy(bytes.begin(), bytes.end(), tail_.begin());
  tail_size_ = bytes.size();
}

void Hasher::update_string(std::string_view text) {
  update_scalar(uint64_t(text.size()));
  update(std::as_bytes(std::span(text.data(), text.size())));
}

ContentHash Hasher::finish() const {
  uint64_t h1 = h1_, h2 = h2_;
  // The reference reads the last len % 16 bytes as two zero-padded little-endian words.
  std::array<std::byte, 16> last{};
  std::copy_n(tail_.begin(), tail_size_, last.begin());
  if (tail_size_ > 8) h2 ^= mix_k2(load_le64(last.data() + 8));
  if (tail_size_ > 0) h1 ^= mix_k1(load_le64(last.data()));
  h1 ^= length_;
  h2 ^= length_;
  h1 += h2;
  h2 += h1;
  h1 = fmix64(h1);
  h2 = fmix64(h2);
  h1 += h2;
  h2 += h1;
  return {h1, h2};
}

ContentHash content_hash(std::span<const std::byte> bytes) {
  Hasher hasher;
  hasher.update(bytes);
  return hasher.finish();
}

}  // namespace pem
