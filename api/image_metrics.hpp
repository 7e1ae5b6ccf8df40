#pragma once
// A render against a reference image, the way ../shared/reference/README.md compares
// them: relative RMSE over RGB, the fraction of pixels whose coverage differs, and the
// perceptual error LDR-FLIP (flip.hpp) of the two as the display shows them.
#include <cstddef>

#include "core/expected.hpp"
#include "flip.hpp"
#include "image/image.hpp"

namespace pem::api {

enum class CompareMask {
  Covered,  // pixels the reference covers (alpha > 0.99, or all without alpha) that the test covers too
  All,      // every pixel (cases whose background is the probe)
};

struct ImageComparison {
  double rel_rmse = 0;           // sqrt(mean((test - ref)^2)) / mean(ref) over the mask, RGB
  // The same of x/(1+x) of every RGB value: a few blinding highlights, which dominate
  // rel_rmse, count here no more than a white pixel.
  double rel_rmse_squashed = 0;
  size_t pixels = 0;             // pixels in the mask
  double coverage_mismatch = 0;  // fraction of all pixels with |alpha_test - alpha_ref| > 0.5
  double flip_mean = 0;          // mean LDR-FLIP over the mask (0 for an empty mask)
  // LDR-FLIP of every pixel (1 channel). The filters see the whole frames, so pixels near
  // the mask's edge feel their uncovered neighbours; only the mean is restricted.
  Image flip_map;
};

// SizeMismatch when the sizes differ; InvalidArgument when either image has fewer than
// 3 channels, or for a pixels-per-degree outside flip.hpp's range. Both frames are
// linear; FLIP sees them through to_display(flip.display).
Expected<ImageComparison> compare_images(const Image& test, const Image& reference,
                                         CompareMask mask = CompareMask::Covered, const FlipOptions& flip = {});

}  // namespace pem::api
