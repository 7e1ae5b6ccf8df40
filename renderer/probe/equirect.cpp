#include "probe/equirect.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pem {

glm::dvec2 direction_to_uv(const Direction& d) {
  const double y = std::clamp(d.y, -1.0, 1.0);
  return {0.5 + std::atan2(d.z, d.x) / (2.0 * std::numbers::pi), std::acos(y) / std::numbers::pi};
}

Direction uv_to_direction(const glm::dvec2& uv) {
  const double phi = 2.0 * std::numbers::pi * (uv.x - 0.5);
  const double theta = std::numbers::pi * uv.y;
  return {std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi)};
}

double row_theta(uint32_t row, uint32_t height) { return std::numbers::pi * (row + 0.5) / height; }

double column_phi(uint32_t column, uint32_t width) { return 2.0 * std::numbers::pi * ((column + 0.5) / width - 0.5); }

double texel_solid_angle(uint32_t row, uint32_t width, uint32_t height) {
  return (2.0 * std::numbers::pi / width) * (std::numbers::pi / height) * std::sin(row_theta(row, height));
}

Direction world_to_probe(const Direction& world, Degrees rotation) {
  // The environment turns by +R about +Y, so the lookup turns by -R.
  const double r = rotation.value * std::numbers::pi / 180.0;
  const double c = std::cos(r), s = std::sin(r);
  return {c * world.x - s * world.z, world.y, s * world.x + c * world.z};
}

glm::dvec3 sample_bilinear(const Image& probe, const glm::dvec2& uv) {
  const double fx = uv.x * probe.width - 0.5;
  const double fy = std::clamp(uv.y * probe.height - 0.5, 0.0, double(probe.height - 1));
  const double x0f = std::floor(fx), y0f = std::floor(fy);
  const double tx = fx - x0f, ty = fy - y0f;
  const auto wrap = [&](double x) {
    const auto w = static_cast<int64_t>(probe.width);
    return static_cast<uint32_t>(((static_cast<int64_t>(x) % w) + w) % w);
  };
  const uint32_t x0 = wrap(x0f), x1 = wrap(x0f + 1.0);
  const uint32_t y0 = static_cast<uint32_t>(y0f), y1 = std::min(y0 + 1, probe.height - 1);
  const auto texel = [&](uint32_t x, uint32_t y) {
    const float* p = probe.at(x, y);
    return glm::dvec3(p[0], p[1], p[2]);
  };
  return (1 - ty) * ((1 - tx) * texel(x0, y0) + tx * texel(x1, y0)) +
         ty * ((1 - tx) * texel(x0, y1) + tx * texel(x1, y1));
}

}  // namespace pem
