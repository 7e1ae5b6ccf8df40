#include "image/exr_preflight.hpp"

#include <algorithm>

namespace pem {
namespace {

constexpr uint32_t kLongNames = 0x400;
constexpr uint32_t kMultipart = 0x1000;

uint32_t read_u32(std::span<const uint8_t> bytes, size_t at) {
  return uint32_t(bytes[at]) | uint32_t(bytes[at + 1]) << 8 | uint32_t(bytes[at + 2]) << 16 |
         uint32_t(bytes[at + 3]) << 24;
}

// A null-terminated string of at most `longest` characters at `at`; npos when none.
size_t string_end(std::span<const uint8_t> bytes, size_t at, size_t longest) {
  const size_t stop = std::min(bytes.size(), at + longest + 1);
  for (size_t i = at; i < stop; ++i)
    if (bytes[i] == 0) return i;
  return std::string::npos;
}

}  // namespace

Status check_exr_attribute_sizes(std::span<const uint8_t> bytes, const std::string& name) {
  if (bytes.size() < 8) return ok_status();
  const uint32_t flags = read_u32(bytes, 4);
  const size_t longest = (flags & kLongNames) ? 255 : 31;
  size_t at = 8;
  while (at < bytes.size()) {
    // One header: attributes until an empty name.
    while (at < bytes.size() && bytes[at] != 0) {
      const size_t name_end = string_end(bytes, at, longest);
      if (name_end == std::string::npos) return ok_status();
      const size_t type_end = string_end(bytes, name_end + 1, longest);
      if (type_end == std::string::npos || type_end + 5 > bytes.size()) return ok_status();
      const auto declared = int32_t(read_u32(bytes, type_end + 1));
      const size_t value = type_end + 5, left = bytes.size() - value;
      if (declared < 0 || size_t(declared) > left) {
        const std::string attribute(reinterpret_cast<const char*>(bytes.data() + at), name_end - at);
        return make_error(ErrorCode::InvalidArgument,
                          name + ": OpenEXR header attribute '" + attribute + "' declares " + std::to_string(declared) +
                              " bytes, but only " + std::to_string(left) + " follow it");
      }
      at = value + size_t(declared);
    }
    ++at;  // the header's terminating null
    // A multipart file's headers end with an empty header.
    if (!(flags & kMultipart) || at >= bytes.size() || bytes[at] == 0) break;
  }
  return ok_status();
}

}  // namespace pem
