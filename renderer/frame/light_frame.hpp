#pragma once
// What the shadow filter reads per frame and per light, mirroring shaders/light_frame.glsl
// field for field (std430 offsets, checked below). The buffer holds the maps'
// DepthBoundsLayout, then one LightFrame per light.
#include <cstddef>
#include <cstdint>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace pem {

struct LightFrame {
  glm::vec3 right;
  float inv_half_width;
  glm::vec3 up;
  float inv_half_height;
  glm::vec3 forward;
  float inv_depth_range;
  glm::vec3 origin;
  float spread;
};
static_assert(sizeof(LightFrame) == 64);
static_assert(offsetof(LightFrame, right) == 0);
static_assert(offsetof(LightFrame, inv_half_width) == 12);
static_assert(offsetof(LightFrame, up) == 16);
static_assert(offsetof(LightFrame, inv_half_height) == 28);
static_assert(offsetof(LightFrame, forward) == 32);
static_assert(offsetof(LightFrame, inv_depth_range) == 44);
static_assert(offsetof(LightFrame, origin) == 48);
static_assert(offsetof(LightFrame, spread) == 60);

constexpr uint32_t kMaxDepthBoundsLevels = 16;

// Where a map's depth pyramid (frame/depth_bounds.hpp) keeps each level: level[k] = (first
// texel in the map's pyramid, texels per side) for k = first_level .. levels, each texel
// covering 2^k x 2^k map texels; level[0] is the map itself. levels = 0: no pyramid, and
// every receiver pays for the filter.
struct DepthBoundsLayout {
  uint32_t pyramid_texels;
  uint32_t levels;
  uint32_t first_level;
  uint32_t unused;
  glm::uvec4 level[kMaxDepthBoundsLevels];
};
static_assert(sizeof(DepthBoundsLayout) == 272);
static_assert(offsetof(DepthBoundsLayout, level) == 16);

// Where the first LightFrame starts: after the layout, at the struct's 16-byte alignment.
constexpr size_t kLightFramesOffset = sizeof(DepthBoundsLayout);
static_assert(kLightFramesOffset % 16 == 0);

}  // namespace pem
