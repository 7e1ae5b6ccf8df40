#include "image/memory_reader.hpp"

#include <algorithm>
#include <cstring>

namespace pem {

MemoryReader::MemoryReader(std::span<const uint8_t> bytes) : IOProxy("", Read), bytes_(bytes) {}

size_t MemoryReader::read(void* buf, size_t size) {
  const size_t n = pread(buf, size, m_pos);
  m_pos += int64_t(n);
  return n;
}

size_t MemoryReader::pread(void* buf, size_t size, int64_t offset) {
  if (offset < 0 || uint64_t(offset) >= bytes_.size()) return 0;
  const size_t n = std::min(size, bytes_.size() - size_t(offset));
  std::memcpy(buf, bytes_.data() + offset, n);
  return n;
}

}  // namespace pem
