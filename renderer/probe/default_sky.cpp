#include "probe/default_sky.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

#include "probe/equirect.hpp"

namespace pem {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Sky above the horizon: deep blue at the zenith, pale near the horizon, brighter
// toward the sun; the ground below is a dim warm grey.
glm::dvec3 sky_radiance(const Direction& d, const Direction& sun, const DefaultSkyParams& p) {
  const double cos_sun = glm::dot(d, sun);
  const double angle = std::acos(std::clamp(cos_sun, -1.0, 1.0));
  if (angle <= p.sun_radius_deg * kDeg) return glm::dvec3(1.0, 0.93, 0.82) * p.sun_radiance;
  if (d.y < 0.0) {
    const double fade = std::exp(d.y * 6.0);  // a soft horizon line
    return glm::mix(glm::dvec3(0.18, 0.16, 0.13), glm::dvec3(0.55, 0.6, 0.68), fade * 0.3);
  }
  const double elevation = std::asin(std::clamp(d.y, 0.0, 1.0));
  const double t = std::pow(1.0 - elevation / (0.5 * std::numbers::pi), 3.0);
  const glm::dvec3 zenith(0.12, 0.25, 0.65), horizon(0.75, 0.82, 0.95);
  const glm::dvec3 base = glm::mix(zenith, horizon, t);
  const double glow = 2.5 * std::exp(-angle / (8.0 * kDeg)) + 0.4 * std::exp(-angle / (35.0 * kDeg));
  return base + glm::dvec3(1.0, 0.85, 0.6) * glow;
}

}  // namespace

Image make_default_sky(const DefaultSkyParams& p) {
  const double el = p.sun_elevation_deg * kDeg, az = p.sun_azimuth_deg * kDeg;
  const Direction sun(std::cos(el) * std::cos(az), std::sin(el), std::cos(el) * std::sin(az));
  Image sky = Image::make(2 * p.height, p.height, 3);
  // 2x2 supersampling per texel keeps the sun's small disc from aliasing.
  for (uint32_t y = 0; y < sky.height; ++y)
    for (uint32_t x = 0; x < sky.width; ++x) {
      glm::dvec3 sum(0.0);
      for (int sy = 0; sy < 2; ++sy)
        for (int sx = 0; sx < 2; ++sx) {
          const glm::dvec2 uv((x + 0.25 + 0.5 * sx) / sky.width, (y + 0.25 + 0.5 * sy) / sky.height);
          sum += sky_radiance(uv_to_direction(uv), sun, p);
        }
      float* px = sky.at(x, y);
      for (int c = 0; c < 3; ++c) px[c] = float(sum[c] / 4.0);
    }
  return sky;
}

}  // namespace pem
