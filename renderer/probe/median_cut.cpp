#include "probe/median_cut.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <queue>
#include <sstream>
#include <utility>

#include <glm/geometric.hpp>

#include "probe/equirect.hpp"

namespace pem {
namespace {

constexpr double kPi = std::numbers::pi;

struct Region {
  TexelRect rect;
  double energy = 0.0;  // luminance energy
};

// Priority-queue order: the largest energy on top, then the topmost, then the leftmost.
// Regions are disjoint, so (y0, x0) makes the order total and the result deterministic.
struct SplitsLater {
  bool operator()(const Region& a, const Region& b) const {
    if (a.energy != b.energy) return a.energy < b.energy;
    if (a.rect.y0 != b.rect.y0) return a.rect.y0 > b.rect.y0;
    return a.rect.x0 > b.rect.x0;
  }
};

bool can_split(const Region& region) { return region.energy > 0.0 && region.rect.texels() > 1; }

// True to cut between columns: the region is wider than tall, measured in angle.
bool cut_between_columns(const SummedAreaTable& sat, const TexelRect& r) {
  if (r.width() == 1) return false;
  if (r.height() == 1) return true;
  const double dphi = 2.0 * kPi / sat.width, dtheta = kPi / sat.height;
  const double mean_sin = (sat.row_solid_angle[r.y1] - sat.row_solid_angle[r.y0]) / (r.height() * dphi * dtheta);
  return r.width() * dphi * mean_sin >= r.height() * dtheta;
}

// Luminance energy of each column (or row) of the region, in order along the split axis.
std::vector<double> strip_energies(const SummedAreaTable& sat, const TexelRect& r, bool columns) {
  std::vector<double> strips;
  if (columns)
    for (uint32_t x = r.x0; x < r.x1; ++x) strips.push_back(rect_luminance_energy(sat, {x, r.y0, x + 1, r.y1}));
  else
    for (uint32_t y = r.y0; y < r.y1; ++y) strips.push_back(rect_luminance_energy(sat, {r.x0, y, r.x1, y + 1}));
  return strips;
}

// The cut s in 1..n-1 (strips [0, s) | [s, n)) of least cost. Exact ties, common where
// strips hold no energy, go to the cut nearest the middle so empty space is halved rather
// than peeled one strip at a time; then to the lower cut.
template <class Cost>
std::size_t best_cut(std::size_t n, Cost cost) {
  std::size_t best = 1;
  double best_cost = cost(best);
  const auto off_centre = [n](std::size_t s) { return s * 2 > n ? s * 2 - n : n - s * 2; };
  for (std::size_t s = 2; s < n; ++s) {
    const double c = cost(s);
    if (c < best_cost || (c == best_cost && off_centre(s) < off_centre(best))) {
      best = s;
      best_cost = c;
    }
  }
  return best;
}

std::size_t median_energy_cut(const std::vector<double>& strips) {
  // Prefix sums local to the region, so the balance is exact to its own energy's precision.
  std::vector<double> prefix(strips.size() + 1, 0.0);
  for (std::size_t k = 0; k < strips.size(); ++k) prefix[k + 1] = prefix[k] + strips[k];
  const double total = prefix.back();
  return best_cut(strips.size(), [&](std::size_t s) { return std::abs(prefix[s] - (total - prefix[s])); });
}

// Energy-weighted spread of strip positions, accumulated one strip at a time (weighted
// Welford: stable, and exactly 0 for a single lit strip). spread[k] covers the first k strips.
std::vector<double> running_spread(const std::vector<double>& strips, bool backward) {
  std::vector<double> spread(strips.size() + 1, 0.0);
  double weight = 0.0, mean = 0.0, sum_sq = 0.0;
  for (std::size_t k = 0; k < strips.size(); ++k) {
    const std::size_t i = backward ? strips.size() - 1 - k : k;
    if (strips[i] > 0.0) {
      const double position = double(i);
      weight += strips[i];
      const double delta = position - mean;
      mean += delta * (strips[i] / weight);
      sum_sq += strips[i] * delta * (position - mean);
    }
    spread[k + 1] = sum_sq;
  }
  return spread;
}

std::size_t min_variance_cut(const std::vector<double>& strips) {
  // Positions are in strips; along one axis the angle per strip is constant, so the
  // minimiser is the same as in radians.
  const std::vector<double> left = running_spread(strips, false), right = running_spread(strips, true);
  const std::size_t n = strips.size();
  return best_cut(n, [&](std::size_t s) { return left[s] + right[n - s]; });
}

std::pair<TexelRect, TexelRect> split(const SummedAreaTable& sat, const TexelRect& r, SplitMethod method) {
  const bool columns = cut_between_columns(sat, r);
  const std::vector<double> strips = strip_energies(sat, r, columns);
  const auto s = static_cast<uint32_t>(method == SplitMethod::MinVariance ? min_variance_cut(strips)
                                                                          : median_energy_cut(strips));
  if (columns) return {{r.x0, r.y0, r.x0 + s, r.y1}, {r.x0 + s, r.y0, r.x1, r.y1}};
  return {{r.x0, r.y0, r.x1, r.y0 + s}, {r.x0, r.y0 + s, r.x1, r.y1}};
}

// Texel-centre directions, separable in (row, column).
struct SphereTables {
  std::vector<double> sin_theta, cos_theta, cos_phi, sin_phi;
  Direction direction(uint32_t x, uint32_t y) const {
    return {sin_theta[y] * cos_phi[x], cos_theta[y], sin_theta[y] * sin_phi[x]};
  }
};

SphereTables sphere_tables(uint32_t width, uint32_t height) {
  SphereTables t;
  for (uint32_t y = 0; y < height; ++y) {
    const double theta = row_theta(y, height);
    t.sin_theta.push_back(std::sin(theta));
    t.cos_theta.push_back(std::cos(theta));
  }
  for (uint32_t x = 0; x < width; ++x) {
    const double phi = 2.0 * kPi * ((x + 0.5) / width - 0.5);
    t.cos_phi.push_back(std::cos(phi));
    t.sin_phi.push_back(std::sin(phi));
  }
  return t;
}

// Sums of weight x direction over the region, weighted by luminance energy and by solid angle.
struct DirectionSums {
  glm::dvec3 by_energy{0.0}, by_solid_angle{0.0};
  double energy = 0.0;
};

DirectionSums direction_sums(const Image& probe, const SphereTables& t, const TexelRect& r) {
  DirectionSums sums;
  for (uint32_t y = r.y0; y < r.y1; ++y) {
    double y_cos = 0, y_sin = 0, y_sum = 0, cos_sum = 0, sin_sum = 0;
    for (uint32_t x = r.x0; x < r.x1; ++x) {
      const double lum = luminance(probe.rgb(x, y));
      y_cos += lum * t.cos_phi[x];
      y_sin += lum * t.sin_phi[x];
      y_sum += lum;
      cos_sum += t.cos_phi[x];
      sin_sum += t.sin_phi[x];
    }
    const double omega = texel_solid_angle(y, probe.width, probe.height);
    const double s = t.sin_theta[y], c = t.cos_theta[y];
    sums.by_energy += omega * glm::dvec3(s * y_cos, c * y_sum, s * y_sin);
    sums.by_solid_angle += omega * glm::dvec3(s * cos_sum, c * r.width(), s * sin_sum);
    sums.energy += omega * y_sum;
  }
  return sums;
}

Direction light_direction(const DirectionSums& sums, double solid_angle, const TexelRect& r, const Image& probe) {
  const bool lit = sums.energy > 0.0;
  const glm::dvec3 sum = lit ? sums.by_energy : sums.by_solid_angle;
  const double weight = lit ? sums.energy : solid_angle;
  // A mean this short is rounding residue of directions that cancel, not a direction.
  if (glm::length(sum) > 1e-9 * weight) return glm::normalize(sum);
  return uv_to_direction({(r.x0 + r.x1) * 0.5 / probe.width, (r.y0 + r.y1) * 0.5 / probe.height});
}

// atan2 keeps small angles exact where acos of a dot product near 1 loses half the digits.
double angle_between(const Direction& a, const Direction& b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

double angular_radius(const SphereTables& t, const Image& probe, const TexelRect& r, const Direction& d) {
  const glm::dvec2 anti = direction_to_uv(-d);
  const double ax = anti.x * probe.width, ay = anti.y * probe.height;
  if (ax >= r.x0 && ax < r.x1 && ay >= r.y0 && ay < r.y1) return kPi;
  double radius = 0.0;
  const auto visit = [&](uint32_t x, uint32_t y) { radius = std::max(radius, angle_between(d, t.direction(x, y))); };
  for (uint32_t x = r.x0; x < r.x1; ++x) {
    visit(x, r.y0);
    visit(x, r.y1 - 1);
  }
  for (uint32_t y = r.y0; y < r.y1; ++y) {
    visit(r.x0, y);
    visit(r.x1 - 1, y);
  }
  return radius;
}

Light make_light(const Image& probe, const SummedAreaTable& sat, const SphereTables& t, const TexelRect& r) {
  Light light;
  light.rect = r;
  light.energy = rect_energy(sat, r);
  light.solid_angle = rect_solid_angle(sat, r);
  light.direction = light_direction(direction_sums(probe, t, r), light.solid_angle, r, probe);
  light.angular_radius = angular_radius(t, probe, r, light.direction);
  return light;
}

Status check_probe(const Image& probe) {
  if (probe.empty() || (probe.channels != 3 && probe.channels != 4) ||
      probe.pixels.size() != std::size_t(probe.width) * probe.height * probe.channels)
    return make_error(ErrorCode::InvalidArgument, "median cut needs a non-empty RGB or RGBA probe");
  if (uint64_t(probe.width) * probe.height >= std::numeric_limits<uint32_t>::max())
    return make_error(ErrorCode::InvalidArgument, "median cut needs a probe of fewer than 2^32 texels");
  for (uint32_t y = 0; y < probe.height; ++y)
    for (uint32_t x = 0; x < probe.width; ++x)
      for (uint32_t c = 0; c < 3; ++c) {
        const float v = probe.at(x, y)[c];
        if (!std::isfinite(v) || v < 0.0f) {
          std::ostringstream out;
          out << "median cut needs finite, non-negative radiance (see validate_probe); texel (x=" << x << ", y=" << y
              << ") channel " << c << " is " << v;
          return make_error(ErrorCode::InvalidArgument, out.str());
        }
      }
  return ok_status();
}

std::string describe_shortfall(const LightSet& set) {
  const auto unlit = std::count_if(set.lights.begin(), set.lights.end(),
                                   [](const Light& l) { return luminance(l.energy) <= 0.0; });
  if (set.produced == 1 && unlit == 1) return "probe has no energy: one light covers the whole map with zero energy";
  if (set.produced == set.requested) return {};
  std::ostringstream out;
  out << "requested " << set.requested << " lights, produced " << set.produced
      << ": every region left is a single texel or has no energy (" << unlit << " of the lights have zero energy)";
  return out.str();
}

}  // namespace

Expected<LightSet> median_cut(const Image& probe, const MedianCutOptions& options) {
  if (options.lights == 0) return make_error(ErrorCode::InvalidArgument, "median cut needs lights >= 1 (got 0)");
  PEM_CHECK(check_probe(probe));
  const SummedAreaTable sat = build_summed_area_table(probe);

  std::vector<TexelRect> done;
  std::priority_queue<Region, std::vector<Region>, SplitsLater> open;
  const auto add = [&](const TexelRect& rect) {
    const Region region{rect, rect_luminance_energy(sat, rect)};
    if (can_split(region)) open.push(region);
    else done.push_back(rect);
  };
  add({0, 0, probe.width, probe.height});
  while (!open.empty() && done.size() + open.size() < options.lights) {
    const TexelRect rect = open.top().rect;
    open.pop();
    const auto [first, second] = split(sat, rect, options.method);
    add(first);
    add(second);
  }
  for (; !open.empty(); open.pop()) done.push_back(open.top().rect);

  LightSet set;
  const SphereTables tables = sphere_tables(probe.width, probe.height);
  for (const TexelRect& rect : done) set.lights.push_back(make_light(probe, sat, tables, rect));
  std::sort(set.lights.begin(), set.lights.end(), [](const Light& a, const Light& b) {
    const double ea = luminance(a.energy), eb = luminance(b.energy);
    if (ea != eb) return ea > eb;
    return a.rect.y0 != b.rect.y0 ? a.rect.y0 < b.rect.y0 : a.rect.x0 < b.rect.x0;
  });
  set.requested = options.lights;
  set.produced = static_cast<uint32_t>(set.lights.size());
  set.note = describe_shortfall(set);
  return set;
}

}  // namespace pem
