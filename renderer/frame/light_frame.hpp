#pragma once
// What the shadow filter reads per frame and per light, mirroring shaders/light_frame.glsl
// field for field (std430 offsets, checked below). The buffer holds kShadowTaps ShadowTaps,
// then one LightFrame per light.
#include <cstddef>
#include <cstdint>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace pem {

constexpr uint32_t kShadowTaps = 12;

struct ShadowTap {
  glm::vec2 search;
  glm::vec2 pcf;
};
static_assert(sizeof(ShadowTap) == 16);
static_assert(offsetof(ShadowTap, search) == 0);
static_assert(offsetof(ShadowTap, pcf) == 8);

struct LightFrame {
  glm::vec3 right;
  float inv_half_width;
  glm::vec3 up;
  float inv_half_height;
  glm::vec3 forward;
  float inv_depth_range;
  glm::vec3 origin;
  float spread;
  glm::vec4 tap_directions[kShadowTaps];
};
static_assert(sizeof(LightFrame) == 256);
static_assert(offsetof(LightFrame, right) == 0);
static_assert(offsetof(LightFrame, inv_half_width) == 12);
static_assert(offsetof(LightFrame, up) == 16);
static_assert(offsetof(LightFrame, inv_half_height) == 28);
static_assert(offsetof(LightFrame, forward) == 32);
static_assert(offsetof(LightFrame, inv_depth_range) == 44);
static_assert(offsetof(LightFrame, origin) == 48);
static_assert(offsetof(LightFrame, spread) == 60);
static_assert(offsetof(LightFrame, tap_directions) == 64);

// Where the first LightFrame starts: after the taps, at the struct's 16-byte alignment.
constexpr size_t kLightFramesOffset = kShadowTaps * sizeof(ShadowTap);
static_assert(kLightFramesOffset % 16 == 0);

}  // namespace pem
