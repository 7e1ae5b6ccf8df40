#include "image_metrics.hpp"

#include <cmath>

#include "image_pair.hpp"

namespace pem::api {
namespace {

Image squashed(const Image& image) {
  Image out = image;
  for (size_t i = 0; i < out.pixels.size(); ++i)
    if (i % out.channels < 3) out.pixels[i] = out.pixels[i] / (1.0f + out.pixels[i]);
  return out;
}

}  // namespace

Expected<ImageComparison> compare_images(const Image& test, const Image& ref, CompareMask mask,
                                         const FlipOptions& flip) {
  PEM_CHECK(check_image_pair(test, ref));
  PEM_TRY(flip_map, flip_error_map(test, ref, flip));
  const auto alpha = [](const Image& img, uint32_t x, uint32_t y) { return img.channels > 3 ? img.at(x, y)[3] : 1.0f; };
  PixelMask compared = all_pixels(ref);
  size_t mismatched = 0;
  for (uint32_t y = 0; y < ref.height; ++y)
    for (uint32_t x = 0; x < ref.width; ++x) {
      const float a_test = alpha(test, x, y), a_ref = alpha(ref, x, y);
      mismatched += std::abs(a_test - a_ref) > 0.5f;
      if (mask == CompareMask::Covered && (a_ref <= 0.99f || a_test < 0.5f)) compared[size_t(y) * ref.width + x] = 0;
    }
  const RgbError error = rgb_error(test, ref, compared);
  ImageComparison out;
  out.rel_rmse = error.rel_rmse;
  out.rel_rmse_squashed = rgb_error(squashed(test), squashed(ref), compared).rel_rmse;
  out.pixels = error.pixels;
  const double total = double(ref.width) * ref.height;
  out.coverage_mismatch = total > 0 ? double(mismatched) / total : 0.0;
  out.flip_mean = masked_mean(flip_map, compared);
  out.flip_map = std::move(flip_map);
  return out;
}

}  // namespace pem::api
