#pragma once
// The light-reach pass's push constants, mirroring shaders/light_reach_params.glsl field
// for field (std430 offsets, checked below).
#include <cstddef>
#include <cstdint>

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

namespace pem {

struct LightReachParams {
  glm::vec4 eye;
  glm::vec2 rotation;  // cos R, sin R
  glm::uvec2 frame_size;
  uint32_t light_count;
  uint32_t first_row;
};

static_assert(sizeof(LightReachParams) == 40);
static_assert(offsetof(LightReachParams, eye) == 0);
static_assert(offsetof(LightReachParams, rotation) == 16);
static_assert(offsetof(LightReachParams, frame_size) == 24);
static_assert(offsetof(LightReachParams, light_count) == 32);
static_assert(offsetof(LightReachParams, first_row) == 36);

}  // namespace pem
