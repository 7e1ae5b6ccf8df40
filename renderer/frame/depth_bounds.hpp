#pragma once
// Depth pyramids of the shadow maps: texel (x, y) of level k covers the map's texels
// [x 2^k, (x + 1) 2^k) x [y 2^k, (y + 1) 2^k) with a plane through their depths, how far
// they lie below and above it, and their least and greatest depth (DepthPlane). The
// shading pass bounds a receiver's whole filter footprint with one to four texels of one
// level: where every depth under it is farther than the receiver's tilted plane the
// receiver is lit, where every one is nearer it is shadowed, and only the rest pays for
// the filter's taps. Levels start at 8 x 8 blocks: narrower footprints are cheap anyway.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec4.hpp>

#include "core/expected.hpp"
#include "frame/light_frame.hpp"
#include "gpu/buffer.hpp"
#include "gpu/context.hpp"

namespace pem {

// The kernel's push constants and a pyramid's texel, mirroring
// shaders/depth_bounds_params.glsl.
struct DepthBoundsParams {
  uint32_t map_size;
  uint32_t block;
  uint32_t source_size;
  uint32_t target_size;
  uint32_t source_offset;
  uint32_t target_offset;
  uint32_t pyramid_texels;
  uint32_t from_map;
  uint32_t maps;
  uint32_t unused[3];
};
static_assert(sizeof(DepthBoundsParams) == 48);

struct DepthPlane {
  glm::vec4 plane;   // a, b.x, b.y (depth ~ a + b . (t - block centre), t in map texels), least
  glm::vec4 spread;  // below, above (the deviations from the plane), greatest, unused
};
static_assert(sizeof(DepthPlane) == 32);

// The map side of a first-level texel.
constexpr uint32_t kFirstDepthBoundsLevel = 3;

// Levels kFirstDepthBoundsLevel .. top of a size x size map's pyramid, halving (rounding
// up) to one texel.
DepthBoundsLayout depth_bounds_layout(uint32_t map_size);

// One pyramid buffer per buffer of maps (`depths[b]` holds `maps_per_buffer` maps, the
// last buffer the rest of `maps`), each map's pyramid after the one before.
Expected<std::vector<gpu::Buffer>> build_depth_bounds(gpu::Context& ctx, const std::vector<gpu::Buffer>& depths,
                                                      size_t maps, uint32_t maps_per_buffer, uint32_t map_size);

}  // namespace pem
