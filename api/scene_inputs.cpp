#include "scene_inputs.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

#include "probe/default_sky.hpp"
#include "scene/default_scene.hpp"
#include "scene/gltf_import.hpp"

namespace pem::api {

Expected<DecodedProbe> load_probe(const std::string& probe) {
  if (probe == "default") {
    DecodedProbe p;
    p.image = make_default_sky();
    p.info.width = p.image.width;
    p.info.height = p.image.height;
    p.info.notes.push_back("probe: built-in procedural sky with a sun");
    PEM_CHECK(measure_probe(p.image, p.info));
    return p;
  }
  return read_probe(probe);
}

Expected<Scene> load_scene(const std::string& scene) {
  if (scene == "default") return make_default_scene();
  return import_gltf(scene);
}

Camera automatic_camera(const Bounds& bounds) {
  if (bounds.empty()) return Camera{{0.0, 1.2, 5.0}, {0.0, 0.5, 0.0}, {0.0, 1.0, 0.0}, 40.0};
  const glm::dvec3 lo(bounds.min), hi(bounds.max);
  const glm::dvec3 centre = 0.5 * (lo + hi);
  const double radius = std::max(0.5 * glm::length(hi - lo), 1e-9);
  const double yfov = 40.0;
  const double distance = 1.1 * radius / std::sin(0.5 * yfov * std::numbers::pi / 180.0);
  const glm::dvec3 from = glm::normalize(glm::dvec3(0.55, 0.35, 0.75));
  return Camera{centre + distance * from, centre, {0.0, 1.0, 0.0}, yfov};
}

Camera view_camera(const std::optional<Camera>& requested, const Scene& scene) {
  if (requested) return *requested;
  if (scene.camera) return Camera{scene.camera->position, scene.camera->target, scene.camera->up, scene.camera->yfov_deg};
  return automatic_camera(scene.bounds);
}

}  // namespace pem::api
