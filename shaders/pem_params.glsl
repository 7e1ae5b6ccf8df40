// The PEM build kernels' jobs and push constants; renderer/pem/pem_params.hpp mirrors them.
//
// A job is one stack's share of a dispatch: an output footprint (x0 < level width; columns
// wrap) stored row-major at out_offset (floats, RGB), an input (a sparse footprint stored the
// same way, or a source rectangle with a row stride), and the first workgroup it owns.
// Workgroups of 64 invocations, one output texel each; group_job[g] names the job of group g.
// in_band_rows: the exact kernel walks the source in bands of this many rows, one dispatch each.
struct PemJob {
  uint out_offset, out_x0, out_y0, out_w, out_h;
  uint in_offset, in_x0, in_y0, in_w, in_h;
  uint in_stride, group_start, in_band_rows;
};

// Each kernel's group_base: the first group of the dispatch (a pass is split into dispatches
// of at most 65535 groups).
struct PemLevel0Params {
  uint probe_w, probe_h, floats_per_buffer, factor, base_w, group_base;
};

struct PemDownsampleParams {
  uint in_w, in_h, group_base;
};

struct PemFilterParams {
  uint width, height;
  uint row_base, shift_base, offset_base;  // in itab
  uint frac_base, pre_base, post_base;     // in ftab
  uint group_base;
};

struct PemExactParams {
  uint src_w, src_h, floats_per_buffer, out_w, out_h, group_base;
  float exponent, epsilon, cos_reach, reach;
  uint band, closed_form;
};

// The fast Lambert level's moments of each stack's level 0 (src_w x src_h), summed by
// groups of texels_per_group texels. group_base: the first group (partials) or stack (total).
struct PemMomentsParams {
  uint src_w, src_h, texels_per_group, group_base;
};

// Lambert passes (s = 1), per job: the region's bounding cap and its moments, for the
// closed form of pem_exact.comp (fast: the moments from pem_moments_total.comp).
struct PemLambertMoments {
  vec3 cap_centre;
  float cap_min_dot;  // the least r.cap_centre at which the whole region lies within the reach; 2: never
  vec3 moment_r;      // sum L_c omega q for c = r, g, b
  vec3 moment_g;
  vec3 moment_b;
  vec3 energy;  // sum L omega
};
