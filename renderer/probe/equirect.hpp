#pragma once
// The equirectangular mapping of spec/conventions.md, in double precision: the one
// place direction <-> (u, v), texel solid angles and probe rotation are defined on the CPU.
// shaders/equirect.glsl mirrors it for the GPU.
#include <cstdint>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/units.hpp"
#include "image/image.hpp"

namespace pem {

// u = 0.5 + atan2(z, x) / 2pi, v = acos(y) / pi.
glm::dvec2 direction_to_uv(const Direction& d);
// phi = 2pi(u - 0.5), theta = pi v, d = (sin theta cos phi, cos theta, sin theta sin phi).
Direction uv_to_direction(const glm::dvec2& uv);

// Polar angle theta of the centre of texel row j.
double row_theta(uint32_t row, uint32_t height);
// Azimuth phi of the centre of texel column i (i < width).
double column_phi(uint32_t column, uint32_t width);
// (2pi/W)(pi/H) sin(theta_j): the solid angle of one texel in row j.
double texel_solid_angle(uint32_t row, uint32_t width, uint32_t height);

// The probe-space direction to look up for a world direction when the environment
// is turned by `rotation` about +Y (counter-clockwise seen from above).
Direction world_to_probe(const Direction& world, Degrees rotation);

// Bilinear lookup between texel centres; u wraps, v clamps. `probe` is RGB or RGBA.
glm::dvec3 sample_bilinear(const Image& probe, const glm::dvec2& uv);

}  // namespace pem
