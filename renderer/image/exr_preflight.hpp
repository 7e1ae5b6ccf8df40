#pragma once
// OpenEXR headers declare each attribute's size, and the decoder allocates what they
// declare before it reads the value: a 344-byte file claiming a 1.7 GB attribute cost
// seconds and gigabytes. A probe is held in memory whole, so no attribute can be larger
// than the bytes after it; those that claim more are refused before decoding, and so are
// subsampled channels or unknown pixel types (which made it allocate gigabytes too).
// Other damage is left to the decoder, which names it.
#include <cstdint>
#include <span>
#include <string>

#include "core/expected.hpp"

namespace pem {

Status check_exr_attribute_sizes(std::span<const uint8_t> bytes, const std::string& name);

}  // namespace pem
