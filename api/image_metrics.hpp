#pragma once
// A render against a reference image, the way ../shared/reference/README.md compares
// them: relative RMSE over RGB, and the fraction of pixels whose coverage differs.
#include <cstddef>

#include "core/expected.hpp"
#include "image/image.hpp"

namespace pem::api {

enum class CompareMask {
  Covered,  // pixels the reference covers (alpha > 0.99, or all without alpha) that the test covers too
  All,      // every pixel (cases whose background is the probe)
};

struct ImageComparison {
  double rel_rmse = 0;           // sqrt(mean((test - ref)^2)) / mean(ref) over the mask, RGB
  size_t pixels = 0;             // pixels in the mask
  double coverage_mismatch = 0;  // fraction of all pixels with |alpha_test - alpha_ref| > 0.5
};

// InvalidArgument when the sizes differ or either image has fewer than 3 channels.
Expected<ImageComparison> compare_images(const Image& test, const Image& reference,
                                         CompareMask mask = CompareMask::Covered);

}  // namespace pem::api
