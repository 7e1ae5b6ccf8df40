// The depth-bounds kernel's push constants; renderer/frame/depth_bounds.hpp mirrors them.
// One level of every map in a buffer, from the map itself (the first level) or from the
// level below.
struct DepthBoundsParams {
  uint map_size;        // texels per side of a map
  uint block;           // map texels per side of one of this level's texels
  uint source_size;     // the level below's size (texels per side); from_map: unused
  uint target_size;     // this level's
  uint source_offset;   // the level below's first texel in a map's pyramid
  uint target_offset;   // this level's
  uint pyramid_texels;  // one map's pyramid
  uint from_map;        // 1: the first level, read from the map itself
  uint maps;            // maps in the buffer
  uint unused0, unused1, unused2;
};

// One texel of a pyramid: over its block of map texels, a plane through the depths and how
// far the depths lie below and above it, and their least and greatest. The plane is in map
// texels (texel centres at integers) about the block's centre: depth ~ a + b . (t - centre).
struct DepthPlane {
  vec4 plane;   // a, b.x, b.y, least depth
  vec4 spread;  // below, above, greatest depth, unused
};
