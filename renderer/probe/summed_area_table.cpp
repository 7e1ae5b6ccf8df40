#include "probe/summed_area_table.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <limits>

#include <glm/common.hpp>

#include "probe/equirect.hpp"

namespace pem {
namespace {

// Neumaier's compensated sum: `low` carries what rounding dropped from `high`.
struct CompensatedSum {
  RadiantEnergy high{0.0}, low{0.0};
  void add(const RadiantEnergy& v) {
    for (int c = 0; c < 3; ++c) {
      const double t = high[c] + v[c];
      low[c] += std::abs(high[c]) >= std::abs(v[c]) ? (high[c] - t) + v[c] : (v[c] - t) + high[c];
      high[c] = t;
    }
  }
  RadiantEnergy value() const { return high + low; }
};

std::size_t slot(const SummedAreaTable& sat, uint32_t x, uint32_t y) { return std::size_t(y) * (sat.width + 1) + x; }

}  // namespace

SummedAreaTable build_summed_area_table(const Image& probe) {
  assert(!probe.empty() && (probe.channels == 3 || probe.channels == 4));
  assert(uint64_t(probe.width) * probe.height < std::numeric_limits<uint32_t>::max());
  SummedAreaTable sat{probe.width, probe.height, {}, {}, {}};
  const std::size_t slots = std::size_t(probe.width + 1) * (probe.height + 1);
  sat.energy.assign(slots, RadiantEnergy{0.0});
  sat.lit.assign(slots, 0);
  sat.row_solid_angle.assign(probe.height + 1, 0.0);

  std::vector<CompensatedSum> columns(probe.width + 1);
  for (uint32_t y = 0; y < probe.height; ++y) {
    const double omega = texel_solid_angle(y, probe.width, probe.height);
    sat.row_solid_angle[y + 1] = sat.row_solid_angle[y] + omega;
    CompensatedSum row;
    uint32_t row_lit = 0;
    for (uint32_t x = 0; x < probe.width; ++x) {
      const RadiantEnergy radiance = probe.rgb(x, y);
      row.add(radiance * omega);
      row_lit += radiance.r > 0 || radiance.g > 0 || radiance.b > 0;
      columns[x + 1].add(row.value());
      sat.energy[slot(sat, x + 1, y + 1)] = columns[x + 1].value();
      sat.lit[slot(sat, x + 1, y + 1)] = sat.lit[slot(sat, x + 1, y)] + row_lit;
    }
  }
  return sat;
}

RadiantEnergy rect_energy(const SummedAreaTable& sat, const TexelRect& r) {
  if (rect_lit_texels(sat, r) == 0) return RadiantEnergy{0.0};
  const auto at = [&](uint32_t x, uint32_t y) { return sat.energy[slot(sat, x, y)]; };
  // Grouped so that the two large terms cancel first; rounding can still leave a tiny
  // negative in a channel that is zero throughout the rect.
  const RadiantEnergy e = (at(r.x1, r.y1) - at(r.x0, r.y1)) - (at(r.x1, r.y0) - at(r.x0, r.y0));
  return glm::max(e, RadiantEnergy{0.0});
}

double rect_luminance_energy(const SummedAreaTable& sat, const TexelRect& rect) {
  return luminance(rect_energy(sat, rect));
}

uint32_t rect_lit_texels(const SummedAreaTable& sat, const TexelRect& r) {
  assert(r.x0 <= r.x1 && r.x1 <= sat.width && r.y0 <= r.y1 && r.y1 <= sat.height);
  const auto at = [&](uint32_t x, uint32_t y) { return sat.lit[slot(sat, x, y)]; };
  return at(r.x1, r.y1) - at(r.x0, r.y1) - at(r.x1, r.y0) + at(r.x0, r.y0);
}

double rect_solid_angle(const SummedAreaTable& sat, const TexelRect& r) {
  return r.width() * (sat.row_solid_angle[r.y1] - sat.row_solid_angle[r.y0]);
}

}  // namespace pem
