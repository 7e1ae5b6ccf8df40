#pragma once
// What every comparison of a test image with a reference shares: the checks that the two
// can be compared pixel for pixel, and the RGB error over a chosen set of pixels.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/expected.hpp"
#include "image/image.hpp"

namespace pem::api {

// SizeMismatch when the sizes differ (naming both), InvalidArgument when either image
// has fewer than 3 channels.
Status check_image_pair(const Image& test, const Image& reference);

// One flag per pixel in row order: 1 where the pixel is compared.
using PixelMask = std::vector<uint8_t>;

PixelMask all_pixels(const Image& image);

// Differences of channels 0-2 over the masked pixels.
struct RgbError {
  size_t pixels = 0;          // pixels in the mask
  double rmse = 0;            // sqrt(mean((test - ref)^2)) over their RGB values
  double rel_rmse = 0;        // rmse / mean(ref) (0 when that mean is not positive)
  double max_abs_error = 0;   // the largest |test - ref| of any channel
  uint32_t worst_x = 0;       // the first pixel in row order holding it
  uint32_t worst_y = 0;
};

// The images must have passed check_image_pair; the mask holds one flag per pixel.
RgbError rgb_error(const Image& test, const Image& reference, const PixelMask& mask);

// The mean of a 1-channel map over the masked pixels (0 for an empty mask).
double masked_mean(const Image& map, const PixelMask& mask);

}  // namespace pem::api
