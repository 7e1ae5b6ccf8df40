#pragma once
// One built PEM level of one light as the shading pass looks it up, mirroring
// shaders/pem_level_entry.glsl field for field (std430 offsets, checked below).
#include <cstddef>
#include <cstdint>

#include <glm/vec3.hpp>

namespace pem {

struct PemLevelEntry {
  uint32_t texel_offset;
  uint32_t width;
  uint32_t height;
  uint32_t pole_blend;
  uint32_t footprint_x0;
  uint32_t footprint_y0;
  uint32_t footprint_width;
  uint32_t footprint_height;
  alignas(16) glm::vec3 top_mean;  // std430 aligns a vec3 to 16 bytes
  alignas(16) glm::vec3 bottom_mean;
};
static_assert(sizeof(PemLevelEntry) == 64);
static_assert(offsetof(PemLevelEntry, texel_offset) == 0);
static_assert(offsetof(PemLevelEntry, width) == 4);
static_assert(offsetof(PemLevelEntry, height) == 8);
static_assert(offsetof(PemLevelEntry, pole_blend) == 12);
static_assert(offsetof(PemLevelEntry, footprint_x0) == 16);
static_assert(offsetof(PemLevelEntry, footprint_y0) == 20);
static_assert(offsetof(PemLevelEntry, footprint_width) == 24);
static_assert(offsetof(PemLevelEntry, footprint_height) == 28);
static_assert(offsetof(PemLevelEntry, top_mean) == 32);
static_assert(offsetof(PemLevelEntry, bottom_mean) == 48);

}  // namespace pem
