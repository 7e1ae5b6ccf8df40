#pragma once
// Partial environment maps: for each median-cut region of a probe, a stack of levels that
// hold that region's radiance alone, prefiltered for glossiness g (pem_levels.hpp has the
// layout and the g of each level). This file: the data types, the CPU lookup, and the
// double-precision CPU reference of the builders; pem_build.hpp builds the same on Vulkan.
//
// Storage is sparse: a level holds only its footprint (the region's rectangle at the level's
// resolution, dilated by the filter's reach); every texel outside it is exactly 0.
// Values are float32 radiance in the probe's units (a 1.6e5 sun is above half-float's range).
#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "core/expected.hpp"
#include "core/units.hpp"
#include "image/image.hpp"
#include "pem/pem_levels.hpp"
#include "probe/median_cut.hpp"
#include "probe/summed_area_table.hpp"

namespace pem {

struct PemLevel {
  uint32_t width = 0, height = 0;
  double glossiness = 0.0;
  // Texels [x0, x1) x [y0, y1); x0 < width, x1 may extend past width (wraps to column 0).
  TexelRect footprint;
  // RGB of the footprint's texels, rows top to bottom, columns from x0 (wrapping).
  // Empty when the level was not built (outside the requested glossiness range).
  std::vector<float> rgb;

  bool built() const { return !rgb.empty(); }
  // Radiance of texel (x, y), x in [0, width): 0 outside the footprint.
  glm::dvec3 texel(uint32_t x, uint32_t y) const;
  size_t bytes() const { return rgb.size() * sizeof(float); }
};

struct PemStack {
  std::vector<PemLevel> levels;  // the layout's levels, level 0 (g = 1) first, Lambert (g = 0) last
  size_t bytes() const;          // texel payload of all levels
};

struct PemSet {
  PemBuildParams params;  // as used: base_width clamped to the probe's width
  std::vector<PemStack> stacks;  // one per light, in the lights' order
  size_t bytes() const;
};

// The checks both builders make. `probe`: RGB or RGBA, width = 2 x height, width a multiple
// of min(base_width, width) and, where narrower than base_width, a valid base width itself;
// `lights`: non-empty rectangles inside the probe (normally the median-cut partition);
// glossiness range within [0, 1]. Errors: InvalidArgument.
Status validate_pem_inputs(const Image& probe, const std::vector<Light>& lights, const PemBuildParams& params);
// The parameters as a build uses them: base_width = min(base_width, probe width).
PemBuildParams pem_effective_params(const Image& probe, const PemBuildParams& params);

// The double-precision reference of build_pem_set_gpu: the same levels, footprints and
// filters, computed on the CPU (slow for large probes in Exact mode). Throws
// std::invalid_argument where validate_pem_inputs fails.
PemSet build_pem_set_cpu(const Image& probe, const std::vector<Light>& lights, const PemBuildParams& params);

// Building blocks of the reference, for tests and the fit of the g mapping (bench_pem):
// - level 0 of a region (box-downsampled by probe.width / base_width);
// - one fast level from the level above it (the 2x2 downsample if spec.downsample, then the
//   filter of pem_fast_tables(spec));
// - the truncated lobe integral (PemLobe) with exponent s of the probe's texels inside
//   each region, at width x height (the normaliser is computed once for all).
PemLevel pem_level0_cpu(const Image& probe, const TexelRect& region, uint32_t base_width);
PemLevel pem_fast_level_cpu(const PemLevel& above, const PemLevelSpec& spec);
std::vector<PemLevel> pem_exact_levels_cpu(const Image& probe, const std::vector<TexelRect>& regions,
                                           double exponent, uint32_t width, uint32_t height);

// Bilinear lookup of one level between texel centres (u wraps, v clamps, as
// sample_bilinear), except that between a polar row's centres and the pole it blends
// linearly toward the row's mean, so the pole has one value; 0 where the level was not built.
glm::dvec3 pem_level_sample(const PemLevel& level, const Direction& r);
// The mean of the mirror level's bilinear samples at the kPemCloudTaps taps (pem_cloud_tap)
// of deviation sigma (radians) around r; the plain sample at sigma = 0.
glm::dvec3 pem_mirror_cloud_sample(const PemLevel& level, const Direction& r, double sigma);
// The stack's radiance for lookup direction r (unit, probe space) at glossiness g: bilinear
// within the two built levels around g, blended with pem_blend's weight; a mirror level
// below g < 1 is read through its cloud (pem_mirror_cloud_sigma).
glm::dvec3 pem_lookup(const PemStack& stack, const Direction& r, Glossiness g);

// Sum over the level's texels of radiance x texel solid angle (spec/conventions.md).
RadiantEnergy pem_level_energy(const PemLevel& level);
// The level as a dense width x height RGB image (zeros outside the footprint).
Image pem_level_image(const PemLevel& level);

// The reference lobe integral, in double: ((s+1)/2pi) * integral of L(w) max(0, r.w)^s dw with
// s = 1/(1-g), where L is the probe's radiance inside `region_or_whole` and 0 elsewhere.
// - s small enough that the lobe spans texels (1/sqrt(s) >= 2 texels): the conventions' sum
//   over the rectangle's texels, each weighted by its solid angle;
// - narrower lobes: a quadrature in the lobe's own frame of the bilinear reconstruction
//   (sample_bilinear) of the masked probe, which tends to the mirror lookup as g -> 1;
// - g = 1: the mirror lookup, the bilinear sample at r.
// Finite for every g in [0, 1].
glm::dvec3 exact_lobe_integral(const Image& probe, const TexelRect& region_or_whole, const Direction& r,
                               Glossiness g);

}  // namespace pem
