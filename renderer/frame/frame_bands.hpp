#pragma once
// Per-pixel buffers of a frame hold bands of rows that fit the device's storage range
// (lavapipe's 128 MiB ends at 8.4 M pixels of 16 bytes); a band is a whole number of the
// 8-row workgroups of the frame's kernels, so no group reaches past its band.
#include <algorithm>
#include <cstdint>
#include <string>

#include <vulkan/vulkan.h>

#include "core/expected.hpp"
#include "gpu/context.hpp"

namespace pem {

// Rows per band for a frame of `width` x `height` whose pixels take `pixel_bytes` each.
inline Expected<uint32_t> frame_band_rows(const gpu::Context& ctx, uint32_t width, uint32_t height,
                                          VkDeviceSize pixel_bytes) {
  const VkDeviceSize row_bytes = VkDeviceSize(width) * pixel_bytes;
  uint32_t rows = uint32_t(std::min<VkDeviceSize>(ctx.info().max_storage_buffer_range / row_bytes, height));
  if (rows < height) rows -= rows % 8;
  if (rows == 0)
    return make_error(ErrorCode::LimitExceeded, "a frame " + std::to_string(width) +
                                                    " pixels wide needs 8 rows of buffers, more than the device's storage range");
  return rows;
}

}  // namespace pem
