#pragma once
// The inputs every kind of render loads the same way: the probe, the scene, and the
// camera to use when neither the request nor the scene gives one.
#include <optional>
#include <string>

#include "core/expected.hpp"
#include "frame/camera.hpp"
#include "image/image_io.hpp"
#include "scene/scene.hpp"

namespace pem::api {

// "default" is the built-in procedural sky; anything else a probe file.
Expected<DecodedProbe> load_probe(const std::string& probe);

// "default" is the built-in scene; anything else a glTF/GLB file.
Expected<Scene> load_scene(const std::string& scene);

// The request's camera, else the scene's first perspective camera, else automatic_camera.
Camera view_camera(const std::optional<Camera>& requested, const Scene& scene);

// Without an explicit or a scene camera: a 3/4 view from the front right, above, framing
// the bounding sphere of the scene vertically (framing_camera's three-quarter view at aspect 1;
// eye height above the origin for an empty scene).
Camera automatic_camera(const Bounds& bounds);

}  // namespace pem::api
