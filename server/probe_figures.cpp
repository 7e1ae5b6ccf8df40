#include "probe_figures.hpp"

#include <algorithm>

#include "lighting/probe_lighting.hpp"
#include "probe/equirect.hpp"
#include "probe/probe_energy.hpp"

namespace pem::server {

ProbeFigures probe_figures(const Image& probe) {
  ProbeFigures f;
  double weighted = 0.0, weights = 0.0;
  for (uint32_t y = 0; y < probe.height; ++y) {
    const double w = texel_solid_angle(y, probe.width, probe.height);
    for (uint32_t x = 0; x < probe.width; ++x) {
      const float* p = probe.at(x, y);
      const double l = 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
      f.peak = std::max(f.peak, l);
      weighted += w * l;
      weights += w;
    }
  }
  f.mean = weights > 0 ? weighted / weights : 0.0;
  const RadiantEnergy energy = probe_energy_cpu(probe);
  f.energy = {energy.x, energy.y, energy.z};
  f.pixel_hash = hash_probe_pixels(probe).hex();
  return f;
}

}  // namespace pem::server
