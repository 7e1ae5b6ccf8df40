#pragma once
// How far a region's light spreads around its direction, weighted by where its energy
// is: the soft shadow of a region follows this, not the region's outline, since a dim
// part of a region darkens little when it is blocked (spec/accuracy-notes.md).
#include <vector>

#include "image/image.hpp"
#include "probe/median_cut.hpp"

namespace pem {

// sqrt(Σ w θ² / Σ w) over the region's texels, w = luminance × solid angle, θ the angle
// between the texel's centre and the light's direction (radians). 0 for a dark region.
double radiance_weighted_spread(const Image& probe, const Light& light);

std::vector<double> radiance_weighted_spreads(const Image& probe, const std::vector<Light>& lights);

}  // namespace pem
