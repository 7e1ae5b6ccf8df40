#include "lobe.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

namespace pem::reference {
namespace {

// (s + 1)/2π · (1 − om)^s for om = 1 − cos α in [0, 1].
double lobe_value(double exponent, double one_minus_cos) {
  if (!(one_minus_cos < 1.0)) return 0.0;
  return (exponent + 1.0) / (2.0 * std::numbers::pi) * std::exp(exponent * std::log1p(-one_minus_cos));
}

}  // namespace

Lobe glossy_lobe(const Direction& normal, const Direction& reflected, double g) {
  const glm::dvec3 axis = normal * (1.0 - g) + reflected * g;
  const double length = glm::length(axis);
  return Lobe{length > 1e-12 ? axis / length : normal, 1.0 / (1.0 - g)};
}

LobeSample sample_lobe(const Lobe& lobe, const glm::dvec2& xi) {
  // cos α = ξ^(1/(s+1)), so 1 − cos α = −expm1(ln ξ/(s + 1)); 1 − ξ lies in (0, 1].
  const double one_minus_cos = -std::expm1(std::log1p(-xi.x) / (lobe.exponent + 1.0));
  const double cos_a = 1.0 - one_minus_cos;
  const double sin_a = std::sqrt(std::max(0.0, one_minus_cos * (2.0 - one_minus_cos)));
  const double phi = 2.0 * std::numbers::pi * xi.y;
  // Duff et al. 2017: an orthonormal basis around the axis without a branch on its direction.
  const Direction& a = lobe.axis;
  const double sign = std::copysign(1.0, a.z);
  const double p = -1.0 / (sign + a.z), q = a.x * a.y * p;
  const glm::dvec3 t(1.0 + sign * a.x * a.x * p, sign * q, -sign * a.x);
  const glm::dvec3 b(q, sign + a.y * a.y * p, -a.y);
  LobeSample s;
  s.direction = glm::normalize(a * cos_a + (t * std::cos(phi) + b * std::sin(phi)) * sin_a);
  s.pdf = lobe_value(lobe.exponent, one_minus_cos);
  return s;
}

double lobe_pdf(const Lobe& lobe, const Direction& d) {
  const double c = glm::dot(lobe.axis, d);
  if (!(c > 0.0)) return 0.0;
  // 1 − cos α from the chord, which keeps its precision where cos α rounds to 1.
  const double one_minus_cos = 0.5 * glm::dot(lobe.axis - d, lobe.axis - d);
  return lobe_value(lobe.exponent, one_minus_cos);
}

double power_heuristic(double own, double other) {
  if (!(own > 0.0)) return 0.0;
  const double r = other / own;
  return 1.0 / (1.0 + r * r);
}

}  // namespace pem::reference
