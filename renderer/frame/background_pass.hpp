#pragma once
// The background: one ray per pixel centre, looked up in the probe exactly as
// spec/conventions.md says (bilinear between texel centres, u wraps, v clamps).
#include "core/expected.hpp"
#include "core/units.hpp"
#include "frame/camera.hpp"
#include "gpu/context.hpp"
#include "image/image.hpp"

namespace pem {

// Returns an RGBA frame: RGB = probe radiance seen through each pixel, alpha = 0
// (no geometry covers a background pixel).
Expected<Image> render_background(gpu::Context& ctx, const Image& probe, Degrees rotation, const CameraBasis& camera);

}  // namespace pem
