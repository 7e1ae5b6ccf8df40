#pragma once
// OpenImageIO reads encoded bytes held in memory through this proxy. Its own IOMemReader
// checks a read's end as offset + size, which wraps for the negative and huge offsets a
// damaged OpenEXR chunk table holds, and then copies from before or past the buffer; here
// a read outside the bytes reads nothing, and the decoder reports the file as truncated.
#include <cstdint>
#include <span>

#include <OpenImageIO/filesystem.h>

namespace pem {

class MemoryReader final : public OIIO::Filesystem::IOProxy {
public:
  explicit MemoryReader(std::span<const uint8_t> bytes);
  const char* proxytype() const override { return "memreader"; }
  size_t read(void* buf, size_t size) override;
  size_t pread(void* buf, size_t size, int64_t offset) override;
  size_t size() const override { return bytes_.size(); }

private:
  std::span<const uint8_t> bytes_;
};

}  // namespace pem
