#pragma once
// Decodes glTF images (PNG, JPEG) held in memory to 8-bit RGBA through OpenImageIO. The
// size is read from the header first, so a small file that would decode to a huge image
// is refused before its pixels are allocated.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/expected.hpp"

namespace pem {

struct PixelBudget {
  uint64_t limit = 0;  // texels all textures together may hold
  uint64_t used = 0;
};

struct DecodedImage {
  uint32_t width = 0;
  uint32_t height = 0;
  std::vector<uint8_t> rgba8;  // row 0 at the top; grey is replicated, missing alpha is 255
};

// Values come back as stored (no colour conversion, alpha not premultiplied); 16-bit files
// are rounded to 8 bits. `name` labels errors. Unsupported for formats other than PNG and
// JPEG, LimitExceeded (naming max_texture_pixels) when the budget would be exceeded,
// InvalidArgument for undecodable bytes.
Expected<DecodedImage> decode_rgba8(std::span<const uint8_t> bytes, const std::string& name, PixelBudget& budget);

}  // namespace pem
