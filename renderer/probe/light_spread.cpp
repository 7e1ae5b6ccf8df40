#include "probe/light_spread.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "probe/equirect.hpp"

namespace pem {

double radiance_weighted_spread(const Image& probe, const Light& light) {
  double weight = 0.0, moment = 0.0;
  const TexelRect& r = light.rect;
  for (uint32_t y = r.y0; y < r.y1 && y < probe.height; ++y) {
    const double omega = texel_solid_angle(y, probe.width, probe.height);
    for (uint32_t x = r.x0; x < r.x1 && x < probe.width; ++x) {
      const float* t = probe.at(x, y);
      const double w = luminance(glm::dvec3(t[0], t[1], t[2])) * omega;
      if (!(w > 0.0)) continue;
      const Direction d = uv_to_direction({(x + 0.5) / probe.width, (y + 0.5) / probe.height});
      const double angle = std::acos(std::clamp(glm::dot(d, light.direction), -1.0, 1.0));
      weight += w;
      moment += w * angle * angle;
    }
  }
  return weight > 0.0 ? std::sqrt(moment / weight) : 0.0;
}

std::vector<double> radiance_weighted_spreads(const Image& probe, const std::vector<Light>& lights) {
  std::vector<double> spreads;
  spreads.reserve(lights.size());
  for (const Light& l : lights) spreads.push_back(radiance_weighted_spread(probe, l));
  return spreads;
}

}  // namespace pem
