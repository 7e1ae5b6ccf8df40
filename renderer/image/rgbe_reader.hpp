#pragma once
// Our own Radiance RGBE (.hdr) decoder. OpenImageIO 2.4's reader rejects a header
// without a "#?" magic line (e.g. only "FORMAT=32-bit_rle_rgbe"), which real files have.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/expected.hpp"
#include "image/image.hpp"

namespace pem {

struct RgbeFile {
  Image image;                     // 3 channels, row 0 = top, m * 2^(e - 136)
  std::vector<std::string> notes;  // header facts the pixels do not reflect (EXPOSURE)
};

// Decodes a whole .hdr file held in memory: flat or new-style RLE scanlines, any
// of the four "-Y/+Y H -X/+X W" orientations. Malformed or truncated data is an
// InvalidArgument error; nothing is read outside `bytes`.
Expected<RgbeFile> decode_rgbe(std::span<const uint8_t> bytes);

}  // namespace pem
