#include "zip_archive.hpp"

#include <zlib.h>

namespace pem::server {
namespace {

void put16(std::string& out, uint32_t v) {
  out.push_back(char(v & 0xff));
  out.push_back(char((v >> 8) & 0xff));
}

void put32(std::string& out, uint32_t v) {
  put16(out, v & 0xffff);
  put16(out, v >> 16);
}

bool safe_name(const std::string& name) {
  if (name.empty() || name.size() > 0xffff || name.front() == '/' || name.find('\\') != std::string::npos) return false;
  size_t start = 0;
  while (start <= name.size()) {
    const size_t end = std::min(name.find('/', start), name.size());
    const std::string part = name.substr(start, end - start);
    if (part.empty() || part == "..") return false;
    start = end + 1;
  }
  return true;
}

// 1980-01-01 00:00, the format's epoch: archives of the same outputs are byte-identical.
constexpr uint32_t kDosTime = 0;
constexpr uint32_t kDosDate = (1 << 5) | 1;

}  // namespace

Expected<std::string> zip_stored(const std::vector<ZipEntry>& entries) {
  if (entries.size() > 0xffff) return make_error(ErrorCode::LimitExceeded, "more than 65535 files for one zip archive");
  std::string out, directory;
  for (const auto& e : entries) {
    if (!safe_name(e.name)) return make_error(ErrorCode::InvalidArgument, "zip entry name '" + e.name + "' is not a relative path");
    if (e.bytes.size() >= 0xffffffffull || out.size() + e.bytes.size() + 30 + e.name.size() >= 0xffffffffull)
      return make_error(ErrorCode::LimitExceeded, "a zip archive past 4 GiB");
    const uint32_t crc = uint32_t(crc32(0L, reinterpret_cast<const Bytef*>(e.bytes.data()), uInt(e.bytes.size())));
    const uint32_t offset = uint32_t(out.size());
    const uint32_t size = uint32_t(e.bytes.size());
    // Local file header: version 2.0, UTF-8 names (bit 11), stored.
    put32(out, 0x04034b50);
    put16(out, 20);
    put16(out, 1 << 11);
    put16(out, 0);
    put16(out, kDosTime);
    put16(out, kDosDate);
    put32(out, crc);
    put32(out, size);
    put32(out, size);
    put16(out, uint32_t(e.name.size()));
    put16(out, 0);
    out += e.name;
    out += e.bytes;
    put32(directory, 0x02014b50);
    put16(directory, (3 << 8) | 20);  // made by Unix, version 2.0
    put16(directory, 20);
    put16(directory, 1 << 11);
    put16(directory, 0);
    put16(directory, kDosTime);
    put16(directory, kDosDate);
    put32(directory, crc);
    put32(directory, size);
    put32(directory, size);
    put16(directory, uint32_t(e.name.size()));
    put16(directory, 0);
    put16(directory, 0);
    put16(directory, 0);
    put16(directory, 0);
    put32(directory, 0100644u << 16);  // -rw-r--r-- as the Unix mode
    put32(directory, offset);
    directory += e.name;
  }
  if (out.size() + directory.size() >= 0xffffffffull) return make_error(ErrorCode::LimitExceeded, "a zip archive past 4 GiB");
  const uint32_t directory_offset = uint32_t(out.size());
  out += directory;
  put32(out, 0x06054b50);
  put16(out, 0);
  put16(out, 0);
  put16(out, uint32_t(entries.size()));
  put16(out, uint32_t(entries.size()));
  put32(out, uint32_t(directory.size()));
  put32(out, directory_offset);
  put16(out, 0);
  return out;
}

}  // namespace pem::server
