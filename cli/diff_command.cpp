#include <cmath>
#include <cstdio>
#include <string>

#include "commands.hpp"
#include "image/image_io.hpp"

namespace pem::cli {

// Compares a render with a reference the way ../shared/reference/README.md says: relative
// RMSE over the pixels the reference covers (alpha > 0.99, or all pixels without alpha)
// whose coverage the test shares, and the fraction of pixels whose coverage differs.
int diff_command(const Args& args) {
  if (args.size() != 2 || args[0] == "--help") {
    std::fputs("usage: pemrender diff TEST.exr REFERENCE.exr\n", args.size() == 2 ? stdout : stderr);
    return args.size() == 2 ? 0 : 64;
  }
  auto test = read_image(args[0]);
  if (!test.ok()) return fail(test.error());
  auto ref = read_image(args[1]);
  if (!ref.ok()) return fail(ref.error());
  if (test->width != ref->width || test->height != ref->height || test->channels < 3 || ref->channels < 3)
    return fail(make_error(ErrorCode::InvalidArgument, "the images differ in size or have fewer than 3 channels"));
  const auto alpha = [](const Image& img, uint32_t x, uint32_t y) { return img.channels > 3 ? img.at(x, y)[3] : 1.0f; };
  double se = 0, sum = 0;
  size_t n = 0, mismatched = 0;
  for (uint32_t y = 0; y < ref->height; ++y)
    for (uint32_t x = 0; x < ref->width; ++x) {
      const float a_test = alpha(*test, x, y), a_ref = alpha(*ref, x, y);
      mismatched += std::abs(a_test - a_ref) > 0.5f;
      if (a_ref <= 0.99f || a_test < 0.5f) continue;
      for (int c = 0; c < 3; ++c) {
        const double d = double(test->at(x, y)[c]) - ref->at(x, y)[c];
        se += d * d;
        sum += ref->at(x, y)[c];
        ++n;
      }
    }
  const double rel = n && sum > 0 ? std::sqrt(se / double(n)) / (sum / double(n)) : 0.0;
  std::printf("relRMSE %.4f%% over %zu covered pixels; coverage mismatch %.3f%% of pixels\n", 100 * rel, n / 3,
              100.0 * double(mismatched) / (double(ref->width) * ref->height));
  return 0;
}

}  // namespace pem::cli
