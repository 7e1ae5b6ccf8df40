#include "image_pair.hpp"

#include <cmath>
#include <string>

namespace pem::api {

Status check_image_pair(const Image& test, const Image& reference) {
  if (test.width != reference.width || test.height != reference.height)
    return make_error(ErrorCode::SizeMismatch, "the images differ in size: " + std::to_string(test.width) + "x" +
                                                   std::to_string(test.height) + " against " +
                                                   std::to_string(reference.width) + "x" +
                                                   std::to_string(reference.height));
  if (test.channels < 3 || reference.channels < 3)
    return make_error(ErrorCode::InvalidArgument, "an image has fewer than 3 channels");
  return ok_status();
}

PixelMask all_pixels(const Image& image) { return PixelMask(size_t(image.width) * image.height, 1); }

RgbError rgb_error(const Image& test, const Image& reference, const PixelMask& mask) {
  RgbError out;
  double se = 0, sum = 0;
  for (uint32_t y = 0; y < reference.height; ++y)
    for (uint32_t x = 0; x < reference.width; ++x) {
      if (!mask[size_t(y) * reference.width + x]) continue;
      ++out.pixels;
      for (int c = 0; c < 3; ++c) {
        const double d = double(test.at(x, y)[c]) - reference.at(x, y)[c];
        se += d * d;
        sum += reference.at(x, y)[c];
        if (std::abs(d) > out.max_abs_error) {
          out.max_abs_error = std::abs(d);
          out.worst_x = x;
          out.worst_y = y;
        }
      }
    }
  const double values = 3.0 * double(out.pixels);
  out.rmse = out.pixels ? std::sqrt(se / values) : 0.0;
  out.rel_rmse = out.pixels && sum > 0 ? out.rmse / (sum / values) : 0.0;
  return out;
}

double masked_mean(const Image& map, const PixelMask& mask) {
  double sum = 0;
  size_t n = 0;
  for (size_t i = 0; i < mask.size(); ++i)
    if (mask[i]) {
      sum += map.pixels[i * map.channels];
      ++n;
    }
  return n ? sum / double(n) : 0.0;
}

}  // namespace pem::api
