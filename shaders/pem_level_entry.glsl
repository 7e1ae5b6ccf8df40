// One built PEM level of one light, as the shading pass looks it up;
// renderer/frame/pem_level_entry.hpp mirrors it.
struct PemLevelEntry {
  uint texel_offset;  // in floats, into the packed texels
  uint width;
  uint height;
  uint pole_blend;  // 1: past a polar row's centres, blend toward the row's mean
  uint footprint_x0;
  uint footprint_y0;
  uint footprint_width;
  uint footprint_height;
  vec3 top_mean;  // the means of the top and bottom rows
  vec3 bottom_mean;
};
