#include "scene_inputs.hpp"

#include "named_view.hpp"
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
    p.info.notes.emplace_back("probe: built-in procedural sky with a sun");
    PEM_CHECK(measure_probe(p.image, p.info));
    return p;
  }
  return read_probe(probe);
}

Expected<Scene> load_scene(const std::string& scene) {
  if (scene == "default") return make_default_scene();
  return import_gltf(scene);
}

Camera automatic_camera(const Bounds& bounds) { return framing_camera(bounds, NamedView::ThreeQuarter, 1.0); }

Camera view_camera(const std::optional<Camera>& requested, const Scene& scene) {
  if (requested) return *requested;
  if (scene.camera) return Camera{scene.camera->position, scene.camera->target, scene.camera->up, scene.camera->yfov_deg};
  return automatic_camera(scene.bounds);
}

}  // namespace pem::api
