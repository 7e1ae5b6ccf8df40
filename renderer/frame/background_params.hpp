#pragma once
// The background pass's push constants, mirroring shaders/background_params.glsl field for
// field (std430 offsets, checked below; the struct's size rounds up to its vec4 alignment).
#include <cstddef>
#include <cstdint>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace pem {

struct alignas(16) BackgroundParams {
  glm::vec4 right;  // xyz: camera right, w: tan(yfov/2) * aspect
  glm::vec4 up;     // xyz: camera up, w: tan(yfov/2)
  glm::vec3 forward;
  uint32_t floats_per_probe_buffer;
  glm::uvec2 frame_size;
  glm::uvec2 probe_size;
  glm::vec2 rotation;  // cos R, sin R
  uint32_t first_row;  // the frame row this dispatch's band of the frame starts at
};
static_assert(sizeof(BackgroundParams) == 80);
static_assert(offsetof(BackgroundParams, right) == 0);
static_assert(offsetof(BackgroundParams, up) == 16);
static_assert(offsetof(BackgroundParams, forward) == 32);
static_assert(offsetof(BackgroundParams, floats_per_probe_buffer) == 44);
static_assert(offsetof(BackgroundParams, frame_size) == 48);
static_assert(offsetof(BackgroundParams, probe_size) == 56);
static_assert(offsetof(BackgroundParams, rotation) == 64);
static_assert(offsetof(BackgroundParams, first_row) == 72);

}  // namespace pem
