// What the shadow filter reads per frame and per light; renderer/frame/light_frame.hpp
// mirrors it.

// Where a map's depth pyramid keeps each level: level[k] = (first texel in the map's
// pyramid, texels per side) for k = first_level .. levels, each texel covering 2^k x 2^k
// map texels; level[0] is the map. levels = 0: no pyramid.
const uint kMaxDepthBoundsLevels = 16u;
struct DepthBoundsLayout {
  uint pyramid_texels;
  uint levels;
  uint first_level;
  uint unused;
  uvec4 level[kMaxDepthBoundsLevels];
};

// A light's shadow map frame (axes, scaled by the box's inverse extents) and the spread of
// its region.
struct LightFrame {
  vec3 right;
  float inv_half_width;
  vec3 up;
  float inv_half_height;
  vec3 forward;
  float inv_depth_range;
  vec3 origin;
  float spread;  // radians, RMS over both axes
};
