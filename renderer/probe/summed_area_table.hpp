#pragma once
// O(1) energy of any texel rectangle of an equirectangular probe: radiance integrated
// over solid angle (spec/conventions.md), per RGB channel, in double precision.
//
// Precision: the prefix sums are built with compensated (Neumaier) summation along rows
// and down columns, so every stored prefix is within a few ulp of the exact sum whatever
// the probe size. A rectangle sum is then four lookups; its absolute error is a few ulp of
// the prefix at the rectangle's far corner, so partition energies add up to the total to
// about 1e-15 relative. A rectangle holding no lit texel (counted exactly, in integers)
// has energy exactly 0, so sparse probes give exact zeros rather than rounding residue.
#include <cstdint>
#include <vector>

#include "core/units.hpp"
#include "image/image.hpp"

namespace pem {

// Texels [x0, x1) x [y0, y1).
struct TexelRect {
  uint32_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  uint32_t width() const { return x1 - x0; }
  uint32_t height() const { return y1 - y0; }
  uint64_t texels() const { return uint64_t(width()) * height(); }
  bool operator==(const TexelRect&) const = default;
};

struct SummedAreaTable {
  uint32_t width = 0, height = 0;
  std::vector<RadiantEnergy> energy;  // (W+1) x (H+1): sum of radiance x texel solid angle above-left
  std::vector<uint32_t> lit;          // (W+1) x (H+1): count of texels with some channel > 0
  std::vector<double> row_solid_angle;  // H+1: sum of one texel's solid angle over the rows above
};

// `probe`: non-empty RGB or RGBA, finite, >= 0 (see validate_probe), under 2^32 texels.
SummedAreaTable build_summed_area_table(const Image& probe);

RadiantEnergy rect_energy(const SummedAreaTable& sat, const TexelRect& rect);
// Rec. 709 luminance of rect_energy: the quantity median cut balances.
double rect_luminance_energy(const SummedAreaTable& sat, const TexelRect& rect);
uint32_t rect_lit_texels(const SummedAreaTable& sat, const TexelRect& rect);
double rect_solid_angle(const SummedAreaTable& sat, const TexelRect& rect);

}  // namespace pem
