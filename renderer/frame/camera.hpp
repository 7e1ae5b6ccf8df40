#pragma once
// The pinhole camera of spec/conventions.md: position, target, up, vertical field of
// view; pixel (x, y), row 0 at the top, is sampled through its centre.
#include <cstdint>

#include <glm/vec3.hpp>

#include "core/expected.hpp"
#include "core/units.hpp"

namespace pem {

struct Camera {
  glm::dvec3 position{0.0, 0.0, 5.0};
  glm::dvec3 target{0.0, 0.0, 0.0};
  glm::dvec3 up{0.0, 1.0, 0.0};
  double yfov_deg = 40.0;
};

// An orthonormal view basis with the image-plane extents folded in.
struct CameraBasis {
  glm::dvec3 position;
  glm::dvec3 forward;
  glm::dvec3 right;
  glm::dvec3 up;
  double tan_half_x = 0.0;  // tan(yfov/2) * aspect
  double tan_half_y = 0.0;  // tan(yfov/2)
  uint32_t width = 0;
  uint32_t height = 0;
};

// Refuses what has no view: a non-finite value, position at target, up parallel to the
// view direction, yfov outside (0, 180), a zero-sized image.
Expected<CameraBasis> make_camera_basis(const Camera& camera, uint32_t width, uint32_t height);

// The unit world-space direction of the ray through the centre of pixel (x, y).
Direction camera_ray(const CameraBasis& basis, uint32_t x, uint32_t y);
// ... through the image point (px, py) in pixels: (x + 0.5, y + 0.5) is the centre of (x, y).
Direction camera_ray_at(const CameraBasis& basis, double px, double py);

}  // namespace pem
