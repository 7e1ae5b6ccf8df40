#pragma once
// The shadow pass's push constants, mirroring shaders/shadow_params.glsl field for field
// (std430 offsets, checked below; the struct's size rounds up to its vec3 alignment of 16).
#include <cstddef>
#include <cstdint>

#include <glm/vec3.hpp>

namespace pem {

struct alignas(16) ShadowParams {
  glm::vec3 right;
  float inv_half_width;
  glm::vec3 up;
  float inv_half_height;
  glm::vec3 forward;
  float inv_depth_range;
  glm::vec3 origin;
  uint32_t material;
  uint32_t metallic_roughness;
};
static_assert(sizeof(ShadowParams) == 80);
static_assert(offsetof(ShadowParams, right) == 0);
static_assert(offsetof(ShadowParams, inv_half_width) == 12);
static_assert(offsetof(ShadowParams, up) == 16);
static_assert(offsetof(ShadowParams, inv_half_height) == 28);
static_assert(offsetof(ShadowParams, forward) == 32);
static_assert(offsetof(ShadowParams, inv_depth_range) == 44);
static_assert(offsetof(ShadowParams, origin) == 48);
static_assert(offsetof(ShadowParams, material) == 60);
static_assert(offsetof(ShadowParams, metallic_roughness) == 64);

}  // namespace pem
