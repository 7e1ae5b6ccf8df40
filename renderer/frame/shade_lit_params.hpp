#pragma once
// The shading pass's push constants, mirroring shaders/shade_lit_params.glsl field for
// field (std430 offsets, checked below).
#include <cstddef>
#include <cstdint>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace pem {

struct ShadeLitParams {
  glm::vec4 eye;
  glm::vec4 right;  // camera right, w tan_half_x
  glm::vec4 up;     // camera up, w tan_half_y
  glm::vec3 background;
  uint32_t background_mode;  // Background: 0 probe, 1 transparent, 2 colour
  glm::vec2 rotation;        // cos R, sin R
  float glossiness;
  uint32_t floats_per_probe_buffer;
  glm::uvec2 frame_size;
  glm::uvec2 probe_size;
  uint32_t light_count;
  uint32_t shadow_map_size;
  uint32_t built_levels;
  uint32_t mode;  // 0 glTF metallic-roughness, 1 the overrides
  uint32_t first_light;
  uint32_t batch_lights;
  uint32_t flags;      // kShadeAdding | kShadeTraced
  uint32_t first_row;  // the frame row this dispatch's band of buffers starts at
};

// adding: add to the frame the earlier dispatches wrote; traced: VIS from the traced
// buffer, no maps.
constexpr uint32_t kShadeAdding = 1;
constexpr uint32_t kShadeTraced = 2;
static_assert(sizeof(ShadeLitParams) == 128);
static_assert(offsetof(ShadeLitParams, eye) == 0);
static_assert(offsetof(ShadeLitParams, right) == 16);
static_assert(offsetof(ShadeLitParams, up) == 32);
static_assert(offsetof(ShadeLitParams, background) == 48);
static_assert(offsetof(ShadeLitParams, background_mode) == 60);
static_assert(offsetof(ShadeLitParams, rotation) == 64);
static_assert(offsetof(ShadeLitParams, glossiness) == 72);
static_assert(offsetof(ShadeLitParams, floats_per_probe_buffer) == 76);
static_assert(offsetof(ShadeLitParams, frame_size) == 80);
static_assert(offsetof(ShadeLitParams, probe_size) == 88);
static_assert(offsetof(ShadeLitParams, light_count) == 96);
static_assert(offsetof(ShadeLitParams, shadow_map_size) == 100);
static_assert(offsetof(ShadeLitParams, built_levels) == 104);
static_assert(offsetof(ShadeLitParams, mode) == 108);
static_assert(offsetof(ShadeLitParams, first_light) == 112);
static_assert(offsetof(ShadeLitParams, batch_lights) == 116);
static_assert(offsetof(ShadeLitParams, flags) == 120);
static_assert(offsetof(ShadeLitParams, first_row) == 124);

}  // namespace pem
