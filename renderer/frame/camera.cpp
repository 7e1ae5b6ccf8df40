#include "frame/camera.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include <glm/geometric.hpp>

namespace pem {
namespace {

bool finite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace

Expected<CameraBasis> make_camera_basis(const Camera& camera, uint32_t width, uint32_t height) {
  if (width == 0 || height == 0)
    return make_error(ErrorCode::InvalidArgument, "image size must be at least 1x1, got " + std::to_string(width) +
                                                      "x" + std::to_string(height));
  if (!finite(camera.position) || !finite(camera.target) || !finite(camera.up) || !std::isfinite(camera.yfov_deg))
    return make_error(ErrorCode::InvalidArgument, "camera: position, target, up and yfov_deg must be finite");
  if (!(camera.yfov_deg > 0.0 && camera.yfov_deg < 180.0))
    return make_error(ErrorCode::InvalidArgument,
                      "camera.yfov_deg must be in (0, 180), got " + std::to_string(camera.yfov_deg));
  const glm::dvec3 view = camera.target - camera.position;
  const double distance = glm::length(view);
  if (!(distance > 0.0))
    return make_error(ErrorCode::InvalidArgument, "camera.position equals camera.target: no view direction");
  const glm::dvec3 forward = view / distance;
  const double up_length = glm::length(camera.up);
  if (!(up_length > 0.0)) return make_error(ErrorCode::InvalidArgument, "camera.up is the zero vector");
  const glm::dvec3 side = glm::cross(forward, camera.up / up_length);
  const double side_length = glm::length(side);
  if (side_length < 1e-9)
    return make_error(ErrorCode::InvalidArgument, "camera.up is parallel to the view direction");

  CameraBasis basis;
  basis.position = camera.position;
  basis.forward = forward;
  basis.right = side / side_length;
  basis.up = glm::cross(basis.right, forward);
  basis.tan_half_y = std::tan(camera.yfov_deg * std::numbers::pi / 360.0);
  basis.tan_half_x = basis.tan_half_y * double(width) / double(height);
  basis.width = width;
  basis.height = height;
  return basis;
}

Direction camera_ray(const CameraBasis& basis, uint32_t x, uint32_t y) {
  return camera_ray_at(basis, x + 0.5, y + 0.5);
}

Direction camera_ray_at(const CameraBasis& basis, double px, double py) {
  const double nx = 2.0 * px / basis.width - 1.0;
  const double ny = 1.0 - 2.0 * py / basis.height;
  return glm::normalize(basis.forward + nx * basis.tan_half_x * basis.right + ny * basis.tan_half_y * basis.up);
}

}  // namespace pem
