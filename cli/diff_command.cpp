#include <cstdio>
#include <string>

#include "commands.hpp"
#include "image/image_io.hpp"
#include "image_metrics.hpp"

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
  auto diff = api::compare_images(*test, *ref);
  if (!diff.ok()) return fail(diff.error());
  std::printf("relRMSE %.4f%% over %zu covered pixels; coverage mismatch %.3f%% of pixels\n", 100 * diff->rel_rmse,
              diff->pixels, 100.0 * diff->coverage_mismatch);
  return 0;
}

}  // namespace pem::cli
