#pragma once
// The G-buffer pass's push constants, mirroring shaders/gbuffer_params.glsl field for field
// (std430 offsets, checked below; the struct's size rounds up to its vec3 alignment of 16).
#include <cstddef>
#include <cstdint>

#include <glm/vec3.hpp>

namespace pem {

struct alignas(16) GBufferParams {
  glm::vec3 eye;
  uint32_t material;
  glm::vec3 right;
  float inv_tan_half_x;
  glm::vec3 up;
  float inv_tan_half_y;
  glm::vec3 forward;
  float near_distance;
  uint32_t metallic_roughness;
};
static_assert(sizeof(GBufferParams) == 80);
static_assert(offsetof(GBufferParams, eye) == 0);
static_assert(offsetof(GBufferParams, material) == 12);
static_assert(offsetof(GBufferParams, right) == 16);
static_assert(offsetof(GBufferParams, inv_tan_half_x) == 28);
static_assert(offsetof(GBufferParams, up) == 32);
static_assert(offsetof(GBufferParams, inv_tan_half_y) == 44);
static_assert(offsetof(GBufferParams, forward) == 48);
static_assert(offsetof(GBufferParams, near_distance) == 60);
static_assert(offsetof(GBufferParams, metallic_roughness) == 64);

}  // namespace pem
