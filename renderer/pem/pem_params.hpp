#pragma once
// The PEM build kernels' jobs, push constants and Lambert moments, mirroring
// shaders/pem_params.glsl field for field (std430 offsets, checked below).
#include <cstddef>
#include <cstdint>

#include <glm/vec3.hpp>

namespace pem {

struct PemJob {
  uint32_t out_offset, out_x0, out_y0, out_w, out_h;
  uint32_t in_offset, in_x0, in_y0, in_w, in_h;
  uint32_t in_stride, group_start, in_band_rows;
};
static_assert(sizeof(PemJob) == 52);
static_assert(offsetof(PemJob, out_offset) == 0 && offsetof(PemJob, out_x0) == 4 && offsetof(PemJob, out_y0) == 8);
static_assert(offsetof(PemJob, out_w) == 12 && offsetof(PemJob, out_h) == 16 && offsetof(PemJob, in_offset) == 20);
static_assert(offsetof(PemJob, in_x0) == 24 && offsetof(PemJob, in_y0) == 28 && offsetof(PemJob, in_w) == 32);
static_assert(offsetof(PemJob, in_h) == 36 && offsetof(PemJob, in_stride) == 40 && offsetof(PemJob, group_start) == 44);
static_assert(offsetof(PemJob, in_band_rows) == 48);

struct PemLevel0Params {
  uint32_t probe_w, probe_h, floats_per_buffer, factor, base_w, group_base;
};
static_assert(sizeof(PemLevel0Params) == 24);
static_assert(offsetof(PemLevel0Params, probe_w) == 0 && offsetof(PemLevel0Params, probe_h) == 4);
static_assert(offsetof(PemLevel0Params, floats_per_buffer) == 8 && offsetof(PemLevel0Params, factor) == 12);
static_assert(offsetof(PemLevel0Params, base_w) == 16 && offsetof(PemLevel0Params, group_base) == 20);

struct PemDownsampleParams {
  uint32_t in_w, in_h, group_base;
};
static_assert(sizeof(PemDownsampleParams) == 12);
static_assert(offsetof(PemDownsampleParams, in_w) == 0 && offsetof(PemDownsampleParams, in_h) == 4);
static_assert(offsetof(PemDownsampleParams, group_base) == 8);

struct PemFilterParams {
  uint32_t width, height;
  uint32_t row_base, shift_base, offset_base;
  uint32_t frac_base, pre_base, post_base;
  uint32_t group_base;
};
static_assert(sizeof(PemFilterParams) == 36);
static_assert(offsetof(PemFilterParams, width) == 0 && offsetof(PemFilterParams, height) == 4);
static_assert(offsetof(PemFilterParams, row_base) == 8 && offsetof(PemFilterParams, shift_base) == 12);
static_assert(offsetof(PemFilterParams, offset_base) == 16 && offsetof(PemFilterParams, frac_base) == 20);
static_assert(offsetof(PemFilterParams, pre_base) == 24 && offsetof(PemFilterParams, post_base) == 28);
static_assert(offsetof(PemFilterParams, group_base) == 32);

struct PemExactParams {
  uint32_t src_w, src_h, floats_per_buffer, out_w, out_h, group_base;
  float exponent, epsilon, cos_reach, reach;
  uint32_t band, closed_form;
};
static_assert(sizeof(PemExactParams) == 48);
static_assert(offsetof(PemExactParams, src_w) == 0 && offsetof(PemExactParams, src_h) == 4);
static_assert(offsetof(PemExactParams, floats_per_buffer) == 8 && offsetof(PemExactParams, out_w) == 12);
static_assert(offsetof(PemExactParams, out_h) == 16 && offsetof(PemExactParams, group_base) == 20);
static_assert(offsetof(PemExactParams, exponent) == 24 && offsetof(PemExactParams, epsilon) == 28);
static_assert(offsetof(PemExactParams, cos_reach) == 32 && offsetof(PemExactParams, reach) == 36);
static_assert(offsetof(PemExactParams, band) == 40 && offsetof(PemExactParams, closed_form) == 44);

struct PemMomentsParams {
  uint32_t src_w, src_h, texels_per_group, group_base;
};
static_assert(sizeof(PemMomentsParams) == 16);
static_assert(offsetof(PemMomentsParams, src_w) == 0 && offsetof(PemMomentsParams, src_h) == 4);
static_assert(offsetof(PemMomentsParams, texels_per_group) == 8 && offsetof(PemMomentsParams, group_base) == 12);

// std430 aligns a vec3 to 16 bytes.
struct PemLambertMoments {
  glm::vec3 cap_centre;
  float cap_min_dot;
  alignas(16) glm::vec3 moment_r;
  alignas(16) glm::vec3 moment_g;
  alignas(16) glm::vec3 moment_b;
  alignas(16) glm::vec3 energy;
};
static_assert(sizeof(PemLambertMoments) == 80);
static_assert(offsetof(PemLambertMoments, cap_centre) == 0 && offsetof(PemLambertMoments, cap_min_dot) == 12);
static_assert(offsetof(PemLambertMoments, moment_r) == 16 && offsetof(PemLambertMoments, moment_g) == 32);
static_assert(offsetof(PemLambertMoments, moment_b) == 48 && offsetof(PemLambertMoments, energy) == 64);

}  // namespace pem
