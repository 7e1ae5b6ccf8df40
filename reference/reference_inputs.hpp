#pragma once
// The checks render_reference makes before it touches its inputs, so bad input comes back
// as an error naming what is wrong rather than as a crash inside a ray query.
#include "core/expected.hpp"
#include "frame/camera.hpp"
#include "image/image.hpp"
#include "reference_tracer.hpp"
#include "scene/scene.hpp"

namespace pem::reference {

Status check_probe(const Image& probe);
Status check_scene(const Scene& scene);
Status check_settings(const CameraBasis& camera, const ReferenceShading& shading, const ReferenceOptions& options);

}  // namespace pem::reference
