#include "gltf_brdf.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

#include "shading/material_model.hpp"

namespace pem::reference {
namespace {

constexpr double kPi = std::numbers::pi;

// An orthonormal frame (t, b, n) without a branch on n's direction (Duff et al. 2017).
void frame(const Direction& n, glm::dvec3& t, glm::dvec3& b) {
  const double sign = std::copysign(1.0, n.z);
  const double p = -1.0 / (sign + n.z), q = n.x * n.y * p;
  t = glm::dvec3(1.0 + sign * n.x * n.x * p, sign * q, -sign * n.x);
  b = glm::dvec3(q, sign + n.y * n.y * p, -n.y);
}

// Smith's G₁ for GGX.
double smith_g1(double alpha, double n_dot_w) {
  const double a2 = alpha * alpha, c2 = n_dot_w * n_dot_w;
  return 2.0 * n_dot_w / (n_dot_w + std::sqrt(a2 + (1.0 - a2) * c2));
}

}  // namespace

double ggx_distribution(double alpha, double n_dot_h) {
  if (!(n_dot_h > 0.0)) return 0.0;
  const double a2 = alpha * alpha;
  const double d = n_dot_h * n_dot_h * (a2 - 1.0) + 1.0;
  return a2 / (kPi * d * d);
}

double smith_visibility(double alpha, double n_dot_v, double n_dot_l) {
  const double a2 = alpha * alpha;
  const double gv = n_dot_l * std::sqrt(n_dot_v * n_dot_v * (1.0 - a2) + a2);
  const double gl = n_dot_v * std::sqrt(n_dot_l * n_dot_l * (1.0 - a2) + a2);
  const double sum = gv + gl;
  return sum > 0.0 ? 0.5 / sum : 0.0;
}

glm::dvec3 schlick_fresnel(const glm::dvec3& f0, double v_dot_h) {
  const double m = std::clamp(1.0 - std::abs(v_dot_h), 0.0, 1.0);
  const double m5 = m * m * m * m * m;
  return f0 + (glm::dvec3(1.0) - f0) * m5;
}

glm::dvec3 gltf_brdf_cos(const GltfSurface& s, const Direction& v, const Direction& l) {
  const double n_dot_l = glm::dot(s.normal, l), n_dot_v = glm::dot(s.normal, v);
  if (!(n_dot_l > 0.0) || !(n_dot_v > 0.0)) return glm::dvec3(0.0);
  const glm::dvec3 h = glm::normalize(v + l);
  const double v_dot_h = glm::dot(v, h);
  const double alpha = std::max(s.roughness * s.roughness, kGgxMirrorAlpha);
  const double specular = smith_visibility(alpha, n_dot_v, n_dot_l) * ggx_distribution(alpha, glm::dot(s.normal, h));
  const glm::dvec3 diffuse = s.base_color / kPi;
  // fresnel_mix(ior 1.5, base = diffuse, layer = specular) and conductor_fresnel(baseColor, specular).
  const double f_dielectric = schlick_fresnel(glm::dvec3(0.04), v_dot_h).x;
  const double diffuse_share = s.averaged_diffuse ? diffuse_under_fresnel(n_dot_v) : 1.0 - f_dielectric;
  const glm::dvec3 dielectric = diffuse * diffuse_share + glm::dvec3(specular * f_dielectric);
  const glm::dvec3 metal = schlick_fresnel(s.base_color, v_dot_h) * specular;
  return (dielectric * (1.0 - s.metallic) + metal * s.metallic) * n_dot_l;
}

BrdfSample sample_ggx_visible(double alpha, const Direction& n, const Direction& v, const glm::dvec2& xi) {
  glm::dvec3 t, b;
  frame(n, t, b);
  const glm::dvec3 vl(glm::dot(v, t), glm::dot(v, b), glm::dot(v, n));
  if (!(vl.z > 0.0)) return {};
  // The view stretched to the unit-roughness configuration, a point on the projected
  // hemisphere, and back.
  const glm::dvec3 vh = glm::normalize(glm::dvec3(alpha * vl.x, alpha * vl.y, vl.z));
  const double len2 = vh.x * vh.x + vh.y * vh.y;
  const glm::dvec3 t1 = len2 > 0.0 ? glm::dvec3(-vh.y, vh.x, 0.0) / std::sqrt(len2) : glm::dvec3(1.0, 0.0, 0.0);
  const glm::dvec3 t2 = glm::cross(vh, t1);
  const double r = std::sqrt(xi.x), phi = 2.0 * kPi * xi.y;
  const double p1 = r * std::cos(phi);
  const double s = 0.5 * (1.0 + vh.z);
  const double p2 = (1.0 - s) * std::sqrt(std::max(0.0, 1.0 - p1 * p1)) + s * r * std::sin(phi);
  const glm::dvec3 nh = p1 * t1 + p2 * t2 + std::sqrt(std::max(0.0, 1.0 - p1 * p1 - p2 * p2)) * vh;
  const glm::dvec3 hl = glm::normalize(glm::dvec3(alpha * nh.x, alpha * nh.y, std::max(0.0, nh.z)));
  const glm::dvec3 h = t * hl.x + b * hl.y + n * hl.z;
  const glm::dvec3 l = 2.0 * glm::dot(v, h) * h - v;
  BrdfSample out;
  out.direction = glm::normalize(l);
  out.pdf = ggx_visible_pdf(alpha, n, v, out.direction);
  return out;
}

double ggx_visible_pdf(double alpha, const Direction& n, const Direction& v, const Direction& l) {
  const double n_dot_v = glm::dot(n, v), n_dot_l = glm::dot(n, l);
  if (!(n_dot_v > 0.0) || !(n_dot_l > 0.0)) return 0.0;
  const glm::dvec3 h = glm::normalize(v + l);
  return smith_g1(alpha, n_dot_v) * ggx_distribution(alpha, glm::dot(n, h)) / (4.0 * n_dot_v);
}

BrdfSample sample_cosine(const Direction& n, const glm::dvec2& xi) {
  glm::dvec3 t, b;
  frame(n, t, b);
  const double r = std::sqrt(xi.x), phi = 2.0 * kPi * xi.y;
  const double z = std::sqrt(std::max(0.0, 1.0 - xi.x));
  BrdfSample out;
  out.direction = glm::normalize(t * (r * std::cos(phi)) + b * (r * std::sin(phi)) + n * z);
  out.pdf = z / kPi;
  return out;
}

double cosine_pdf(const Direction& n, const Direction& l) { return std::max(glm::dot(n, l), 0.0) / kPi; }

}  // namespace pem::reference
