#pragma once
// The level <-> glossiness mapping of partial environment maps (PEMs), and the level
// geometry both PEM builders (CPU reference and Vulkan) share: resolutions, footprints,
// the fast filter's row tables and the exact filter's truncated lobe. docs/pem.md has the
// derivation and the measured figures.
//
// Layout of a stack for base width B (a power of two >= 8; W_min = min(32, B)):
//   level 0       B x B/2, the region's texels (box-downsampled from the probe), g = 1: the mirror.
//   levels 1..P   width max(B >> k, W_min). Fast: a 2x2 downsample of level k-1 while the
//                 width is above W_min (level 1: after one 5x5 pass at level 0's resolution,
//                 PemLevelSpec::prefilter), then a 5x5 binomial filter whose taps are
//                 `tap_step` texels apart (1; then 2, 4, ... once the width is W_min: "a trous").
//                 Level k has g_k = 1 - 1/s_k, s_k = a / V_k - b, V_k the cumulative angular
//                 variance (rad^2 per axis) of the fast chain, a and b fitted by least squares
//                 against the exact lobe (pem_pyramid_exponent). Pyramid levels stop before s_k
//                 would fall below kPemMinPyramidExponent. Exact mode uses the same g_k.
//   level P+1     W_min x W_min/2, g = 0, s = 1: Lambert, by the lobe integral in both modes
//                 (it is small, and the pyramid cannot reach a clamped cosine: 35 % off).
// Between levels a lookup interpolates with the point-source L2-optimal weight (pem_blend).
#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec2.hpp>

#include "core/expected.hpp"
#include "core/units.hpp"
#include "probe/summed_area_table.hpp"

namespace pem {

enum class PemFilter {
  Fast,   // 2x2 downsample + 5x5 equirect-aware binomial per level (energy and constants kept)
  Exact,  // the normalised lobe integral of the region's radiance at the probe's resolution
};

struct PemBuildParams {
  uint32_t base_width = 256;  // width of level 0; a power of two >= 8 (clamped to the probe's width)
  PemFilter filter = PemFilter::Fast;
  // Only the levels needed for lookups with g in [min, max] are built (plus one neighbour
  // each side, for interpolation); the others stay in the stack with no texels.
  double min_glossiness = 0.0;
  double max_glossiness = 1.0;
};

// Levels narrower than this keep this width: below 32 x 16 the conventions' midpoint texel
// solid angles miss 4 pi by 0.64 % (16 x 8), so no level could keep both a constant probe
// constant (1e-3) and every region's energy (0.5 %).
inline constexpr uint32_t kPemMinWidth = 32;
// The exact filter's lobe is truncated where max(0, cos)^s falls below this fraction of its
// peak (and the pedestal is subtracted, so the kernel is continuous; see PemLobe).
inline constexpr double kPemLobeEpsilon = 1e-4;
// Pyramid levels whose fitted exponent would fall below this are not made: the Lambert
// level (s = 1) follows instead.
inline constexpr double kPemMinPyramidExponent = 3.0;
// The 5-tap binomial of the fast filter, 1-4-6-4-1 / 16 (variance 1 texel^2).
inline constexpr double kPemBinomial[5] = {1.0 / 16, 4.0 / 16, 6.0 / 16, 4.0 / 16, 1.0 / 16};

enum class PemLevelKind { Mirror, Pyramid, Lambert };

struct PemLevelSpec {
  uint32_t width = 0, height = 0;
  PemLevelKind kind = PemLevelKind::Mirror;
  double glossiness = 1.0;  // g_k
  double exponent = 0.0;    // s_k = 1/(1 - g_k); +inf for the mirror level
  // Fast filter only (Pyramid levels).
  bool downsample = false;  // 2x2 downsample of level k-1 first (else same resolution)
  // Level 1 only: the 5x5 filter (step 1) at level 0's resolution before the downsample, so
  // that level 0's unfiltered texels are band-limited before they are decimated.
  bool prefilter = false;
  uint32_t tap_step = 0;    // texels between the binomial's taps, in this level's grid
  double variance = 0.0;    // cumulative angular variance of the fast chain, rad^2 per axis
};

struct PemLayout {
  uint32_t base_width = 0;
  std::vector<PemLevelSpec> levels;  // level 0 first (g = 1), Lambert last (g = 0)
};

// Errors: InvalidArgument when base_width is not a power of two >= 8.
Expected<PemLayout> pem_layout(uint32_t base_width);

// The exponent of a Pyramid level: s_k = kPemFitScale / V_k - kPemFitOffset. Variance
// matching alone (sigma^2 = 1/s) gives 1 and 0; the constants are the least-squares fit of
// `bench_pem --fit` (each fast level against the exact lobe integral, docs/pem.md).
inline constexpr double kPemFitScale = 0.968;
inline constexpr double kPemFitOffset = 1.010;
double pem_pyramid_exponent(double variance);

// s = 1/(1 - g), +inf at g >= 1; g is clamped to [0, 1].
double pem_exponent(Glossiness g);

// A lookup at glossiness g reads (1 - t) x level `lower` + t x level `upper`.
struct PemBlend {
  uint32_t lower = 0, upper = 0;
  double t = 0.0;
};
// Levels are blended as if each were a Gaussian blur of variance v (pem_blend_variance):
// v = 1/(s + 2) = (1 - g)/(3 - 2g) (the variance of the cos^s lobe, E[1 - cos] = 1/(s+2)),
// except the mirror level, which stands for its widest cloud of taps (pem_mirror_cloud_sigma):
// one texel per axis, v = (pi/H)^2.
// The lookup's own v(g) falls between two levels' va < vb, and t is the weight that makes
// (1 - t) G_va + t G_vb nearest to G_v in L2 for a point source:
//   t = (A(va,va) - A(va,vb) - A(va,v) + A(vb,v)) / (A(va,va) + A(vb,vb) - 2 A(va,vb)), A(x,y) = 1/(x+y).
// Linear weights in any of g, sqrt(1-g) or 1/(s+2) leave a sharp copy of a sun over its blur
// (relative RMS error 12-34 % against the lobe integral on the synthetic sky, vs 8 % here;
// docs/pem.md); on smooth probes these weights cost ~1 % more than linear in 1/(s+2).
double pem_blend_variance(double glossiness, uint32_t height);
// Lookups with g < 1 whose lower level is the mirror read it through a cloud of
// kPemCloudTaps bilinear taps around r', a Gaussian of per-axis deviation
// sqrt(min(v(g), (pi/H)^2)): the cos^s lobe itself on the mirror level's bilinear
// reconstruction, up to one texel. Mixing in the next level instead (s = 300 at base 256)
// put its wide tails on sources a few texels away: a 3200-radiance studio light read at
// s = 2700 came out 2.0x the lobe integral (docs/pem.md, "Near-mirror lookups").
inline constexpr uint32_t kPemCloudTaps = 16;
// Tap i of a unit Gaussian (golden-angle spiral, radii at the Rayleigh quantiles).
glm::dvec2 pem_cloud_tap(uint32_t i);
// The cloud's per-axis deviation (radians) for a lookup variance v on a mirror level of
// height H; 0 at g = 1, so the cloud tends to the plain bilinear mirror lookup.
double pem_mirror_cloud_sigma(double lookup_variance, uint32_t mirror_height);

// `level_variance`: increasing v of the levels to blend between (at least one); g whose v is
// outside their range uses the nearest end.
PemBlend pem_blend(std::span<const double> level_variance, Glossiness g);

// The levels to build for lookups with g in [min_g, max_g]: those inside, plus the nearest
// level on each side. Always at least one level.
std::vector<bool> pem_needed_levels(const PemLayout& layout, double min_g, double max_g);

// The truncated, continuous lobe of the exact filter: k(a) = max(0, cos^s a - eps), zero
// beyond the reach acos(eps^(1/s)). An exact level's texel at direction r is
//   sum_q L(q) omega(q) k(r.q) / Z(r),   Z(r) = sum over all texels q of the sphere of omega(q) k(r.q),
// the lobe normalised by the same quadrature (so a constant probe stays constant to float
// precision, also near the poles where the analytic norm and the midpoint rule part by up
// to ~1 %). Z depends only on the output row (the grids are aligned): pem_exact_row_norms.
struct PemLobe {
  double exponent = 1.0;
  double epsilon = kPemLobeEpsilon;
  double cos_reach = 0.0;  // eps^(1/s)
  double reach = 0.0;      // acos(cos_reach), radians
  double norm = 1.0;       // its integral over the sphere: 2 pi [(1 - eps^((s+1)/s))/(s+1) - eps (1 - eps^(1/s))]
};
PemLobe pem_lobe(double exponent, double epsilon = kPemLobeEpsilon);
// k as a function of x = 1 - cos a (accurate for small angles); 0 beyond the reach.
double pem_lobe_weight(const PemLobe& lobe, double one_minus_cos);

// Up to two column intervals [a, b) of a source row (at cos/sin theta_q, of a width-wide map)
// that hold every texel centre within the lobe's reach of the direction (theta_r, phi_r),
// clipped to the columns [x0, x1): the walk of the exact filter, one column of margin each
// side. shaders/pem_exact.comp does the same in float.
struct PemColumnSpans {
  uint32_t a[2] = {0, 0}, b[2] = {0, 0};
  int count = 0;
};
PemColumnSpans pem_reach_columns(double cos_reach, double cos_r, double sin_r, double phi_r, double cos_q,
                                 double sin_q, uint32_t x0, uint32_t x1, uint32_t width);
// The rows [first, last) of a source map (height rows) within the reach of colatitude theta_r.
void pem_reach_rows(double theta_r, double reach, uint32_t height, int64_t& first, int64_t& last);

// Z(r) of every row of a width x height level whose texels integrate a source_width x
// source_height map, in double.
std::vector<double> pem_exact_row_norms(const PemLobe& lobe, uint32_t source_width, uint32_t source_height,
                                        uint32_t width, uint32_t height);

// ---- Footprints: exclusive-end texel rectangles; x0 < width, x1 - x0 <= width, x past the
// width wraps; the whole row range is [0, height). --------------------------------------

// A region's rectangle of the probe (probe_width = factor x level width) mapped to level 0.
TexelRect pem_level0_footprint(const TexelRect& region, uint32_t factor);
// A footprint of a width x height level after the 2x2 downsample.
TexelRect pem_downsample_footprint(const TexelRect& fp, uint32_t width);

// The fast filter of one Pyramid level: tables indexed by the level's rows.
struct PemFastTables {
  uint32_t width = 0, height = 0, tap_step = 1;
  // out(p) = post[y_p] * sum_taps w_i w_j * pre[y_q] * in_bilinear(q): a symmetric kernel,
  // scaled (Sinkhorn) so that constants and energy are both kept exactly.
  std::vector<double> pre, post;
  // Tap row j in -2..2 of output row y (index y * 5 + j + 2): the input row it reads and the
  // half-turn (0 or width/2) added to its columns when it folds over a pole.
  std::vector<uint32_t> tap_row, tap_shift;
  // Tap (j, i) of output row y (index (y * 5 + j + 2) * 5 + i + 2) reads the input row at
  // column x + shift + i * c, c = tap_step / sqrt(sin theta_p sin theta_q) clamped to
  // width / 4: bilinearly between x + shift + offset and the next column, `frac` of the way.
  std::vector<int32_t> tap_offset;
  std::vector<double> tap_frac;
  int32_t max_offset = 0;  // largest |offset| + 1 over the taps, for footprints
};
PemFastTables pem_fast_tables(const PemLevelSpec& spec);
// The spec of the prefilter pass (PemLevelSpec::prefilter) over a level `width` wide.
PemLevelSpec pem_prefilter_spec(uint32_t width);
// The footprint of the filtered level, given the footprint of its input (at the same size).
TexelRect pem_filter_footprint(const PemFastTables& tables, const TexelRect& input);

// The footprint at a width x height level of the lobe integral of a source rectangle of a
// source_width x source_height map (no wrap in the source): every texel whose centre lies
// within the reach of some source texel centre, plus one texel of margin.
TexelRect pem_exact_footprint(const TexelRect& source, uint32_t source_width, uint32_t source_height,
                              double reach, uint32_t width, uint32_t height);

// True when texel (x, y), x in [0, width), lies in the footprint.
inline bool pem_in_footprint(const TexelRect& fp, uint32_t width, uint32_t x, uint32_t y) {
  if (y < fp.y0 || y >= fp.y1) return false;
  const uint32_t dx = (x + width - fp.x0 % width) % width;
  return dx < fp.width();
}

}  // namespace pem
