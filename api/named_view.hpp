#pragma once
// Views named by where the camera stands around a scene's bounds, for thumbnails and
// batches. glTF's +Z is the front and +Y up; left (-X) and right (+X) are the viewer's
// when facing the front, as in Blender's named views.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/expected.hpp"
#include "frame/camera.hpp"
#include "scene/scene.hpp"

namespace pem::api {

// "three-quarter" is the classic front-right-above view that automatic_camera gives.
enum class NamedView { Front, Back, Left, Right, Top, ThreeQuarter };

// front, back, left, right, top, three-quarter; anything else an InvalidArgument naming the choices.
Expected<NamedView> parse_named_view(std::string_view name);
const char* to_string(NamedView view);
// A comma-separated list of names ("front,top"), in the order given.
Expected<std::vector<NamedView>> parse_named_views(std::string_view list);

// Looks at the centre of the bounds from the view's direction, far enough that the whole
// bounding sphere, with a margin, is in the frame at `aspect` (width / height), portrait
// frames included. An empty scene gets automatic_camera's eye-height view.
Camera framing_camera(const Bounds& bounds, NamedView view, double aspect);

}  // namespace pem::api
