#pragma once
// Median cut (Debevec 2005): the probe is cut into N rectangles of about equal energy and
// each becomes one light. The rectangles partition the map exactly: every texel is in one.
//
// - The region with the largest luminance energy is split next (ties: topmost, then
//   leftmost), across its longer side measured in angle (width = columns x 2pi/W x mean
//   sin theta of its rows, height = rows x pi/H; a side one texel long is never cut), at
//   the texel boundary chosen by SplitMethod (ties: the boundary nearest the middle).
// - A region with no energy or a single texel is never split. When every region is such,
//   fewer than N lights come back and LightSet::note says why. Regions with no energy stay
//   in the set as lights of zero energy, so the rects still cover the map; renderers may
//   skip them.
// - An all-black probe gives one light covering the whole map, zero energy, and a note.
#include <cstdint>
#include <string>
#include <vector>

#include "core/expected.hpp"
#include "core/units.hpp"
#include "image/image.hpp"
#include "probe/summed_area_table.hpp"

namespace pem {

enum class SplitMethod {
  MedianEnergy,  // Debevec 2005: the boundary that best balances the two halves' energy
  MinVariance,   // Viriyothai & Debevec 2009: the boundary minimising the energy-weighted
                 // squared angular spread of both halves, taken along the split axis
};

struct MedianCutOptions {
  uint32_t lights = 0;  // N >= 1; required
  SplitMethod method = SplitMethod::MedianEnergy;
};

struct Light {
  // Luminance-energy-weighted mean of the texel directions, normalised. Regions with no
  // energy use the solid-angle-weighted mean; where the mean vanishes (a region spread
  // evenly all round, such as the whole map) the direction of the region's centre.
  Direction direction{0.0};
  RadiantEnergy energy{0.0};  // sum over the region of radiance x texel solid angle
  double solid_angle = 0.0;   // sum of the region's texel solid angles, steradians
  // Largest angle, radians, between `direction` and the centres of the region's edge
  // texels (first and last row and column); pi where the region contains the antipode of
  // `direction`. Measured to texel centres, so it falls short of the region's outer edge
  // by up to half a texel (a single-texel light has radius 0).
  double angular_radius = 0.0;
  TexelRect rect;
};

struct LightSet {
  std::vector<Light> lights;  // largest luminance energy first (ties: topmost, then leftmost)
  uint32_t requested = 0;
  uint32_t produced = 0;
  std::string note;  // empty unless fewer lights came back than requested, or the probe is black
};

// `probe`: RGB or RGBA, finite, >= 0 (see validate_probe); any W x H under 2^32 texels.
// Errors: InvalidArgument for N = 0 or a probe that breaks those rules.
Expected<LightSet> median_cut(const Image& probe, const MedianCutOptions& options);

}  // namespace pem
