#pragma once
// HDR-FLIP: P. Andersson, J. Nilsson, P. Shirley and T. Akenine-Möller, "Visualizing
// Errors in Rendered High Dynamic Range Images", Eurographics 2021. Both linear HDR
// images are exposed over a range of stops taken from the reference, tone mapped with
// ACES and compared with LDR-FLIP at every exposure; a pixel's error is its largest.
// Follows NVlabs/flip (FLIP.h: computeExposures, evaluate), the authors' implementation.
#include "core/expected.hpp"
#include "flip.hpp"
#include "image/image.hpp"
#include "image_pair.hpp"

namespace pem::api {

// HDR-FLIP's exposure range, in stops (a multiplier of 2^stop).
struct HdrExposures {
  double start = 0;
  double stop = 0;
  int count = 0;
};

// The authors' automatic range from the reference's luminance over the masked pixels:
// start = log2(x_max / Y_max), stop = log2(x_max / Y_median), where the ACES curve
// reaches 0.85 at x_max; count = max(2, ceil(stop - start)). Y_median is the upper
// median, as theirs. Where it is 0 (a mostly black reference, whose stop would be
// infinite) the median of the positive luminances is used; with none, start = stop = 0.
HdrExposures hdr_flip_exposures(const Image& reference, const PixelMask& mask);

// The per-pixel HDR-FLIP error (1 channel, in [0, 1]) over the given exposures. The same
// errors as ldr_flip, which checks the images and ppd.
Expected<Image> hdr_flip(const Image& test, const Image& reference, const HdrExposures& exposures,
                         double ppd = kFlipDefaultPpd);

}  // namespace pem::api
