#pragma once
// Turning a probe about +Y (spec/conventions.md: +R moves content at +X toward -Z) by
// resampling it, so everything downstream sees an unrotated map.
#include "core/units.hpp"
#include "image/image.hpp"

namespace pem {

enum class RotationResampling {
  None,        // the rotation is a whole number of turns: the image is unchanged
  ExactShift,  // a multiple of 360/W degrees (within 1e-6 texel): columns move by whole texels, no blur
  Bilinear,    // anything else: each texel is a bilinear lookup
};

struct RotatedProbe {
  Image image;  // RGB
  RotationResampling resampling = RotationResampling::None;
};

// Texel (i, j) of the result holds `probe` looked up at world_to_probe(direction of the
// centre of (i, j), rotation). `probe` is a non-empty RGB image; `rotation` is finite.
RotatedProbe rotate_probe(Image probe, Degrees rotation);

}  // namespace pem
