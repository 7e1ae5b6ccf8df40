#include "image/exr_preflight.hpp"

#include <algorithm>

namespace pem {
namespace {

constexpr uint32_t kMultipart = 0x1000;

uint32_t read_u32(std::span<const uint8_t> bytes, size_t at) {
  return uint32_t(bytes[at]) | uint32_t(bytes[at + 1]) << 8 | uint32_t(bytes[at + 2]) << 16 |
         uint32_t(bytes[at + 3]) << 24;
}

// A name from the file as a message may show it: bytes outside printable ASCII become '?',
// so a hostile name cannot put invalid UTF-8 into a JSON error.
std::string printable(std::span<const uint8_t> bytes, size_t from, size_t to) {
  std::string out;
  for (size_t i = from; i < to; ++i) out += bytes[i] >= 0x20 && bytes[i] < 0x7f ? char(bytes[i]) : '?';
  return out;
}

// Channels of a "chlist" value: each sampled at every pixel (a probe has no subsampled
// channels) and of a pixel type OpenEXR knows. A subsampled channel with a wild sampling
// made the decoder allocate gigabytes.
Status check_channels(std::span<const uint8_t> value, const std::string& name) {
  size_t at = 0;
  while (at < value.size() && value[at] != 0) {
    size_t end = at;
    while (end < value.size() && value[end] != 0) ++end;
    if (end + 17 > value.size()) return ok_status();
    const std::string channel = printable(value, at, end);
    const uint32_t type = read_u32(value, end + 1);
    const auto x_sampling = int32_t(read_u32(value, end + 9)), y_sampling = int32_t(read_u32(value, end + 13));
    if (type > 2)
      return make_error(ErrorCode::InvalidArgument,
                        name + ": OpenEXR channel '" + channel + "' has pixel type " + std::to_string(type) +
                            ", not UINT, HALF or FLOAT");
    if (x_sampling != 1 || y_sampling != 1)
      return make_error(ErrorCode::InvalidArgument,
                        name + ": OpenEXR channel '" + channel + "' is sampled every " + std::to_string(x_sampling) +
                            " x " + std::to_string(y_sampling) + " pixels; a probe needs every channel at every pixel");
    at = end + 17;
  }
  return ok_status();
}

// The value sizes of OpenEXR's fixed-size attribute types. The decoder reads that many
// bytes whatever the header declares, so a box2i declared 10 bytes long shifts the rest of
// its header: garbage names and sizes, and a multi-gigabyte allocation followed.
size_t fixed_size(const std::string& type) {
  if (type == "box2i" || type == "box2f") return 16;
  if (type == "v3i" || type == "v3f") return 12;
  if (type == "v2i" || type == "v2f" || type == "double") return 8;
  if (type == "int" || type == "float") return 4;
  if (type == "compression" || type == "lineOrder") return 1;
  return 0;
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
  // Names are at most 31 characters without the long-names flag, but the decoder reads
  // longer ones anyway: every name up to 255 is walked.
  const size_t longest = 255;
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
        const std::string attribute = printable(bytes, at, name_end);
        return make_error(ErrorCode::InvalidArgument,
                          name + ": OpenEXR header attribute '" + attribute + "' declares " + std::to_string(declared) +
                              " bytes, but only " + std::to_string(left) + " follow it");
      }
      const std::string type = printable(bytes, name_end + 1, type_end);
      const size_t expected = fixed_size(type);
      if (expected != 0 && size_t(declared) != expected) {
        const std::string attribute = printable(bytes, at, name_end);
        return make_error(ErrorCode::InvalidArgument, name + ": OpenEXR header attribute '" + attribute + "' of type " +
                                                          type + " declares " + std::to_string(declared) +
                                                          " bytes, not " + std::to_string(expected));
      }
      if (type == "chlist") PEM_CHECK(check_channels(bytes.subspan(value, size_t(declared)), name));
      at = value + size_t(declared);
    }
    ++at;  // the header's terminating null
    // A multipart file's headers end with an empty header.
    if (!(flags & kMultipart) || at >= bytes.size() || bytes[at] == 0) break;
  }
  return ok_status();
}

}  // namespace pem
