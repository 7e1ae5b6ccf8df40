#pragma once
// Shading with soft visibility per light: pixel = albedo x Σ_i VIS_i x PEM_i(r', g).
#include "core/expected.hpp"
#include "frame/camera.hpp"
#include "frame/gbuffer_pass.hpp"
#include "frame/shading_pass.hpp"
#include "frame/shadow_pass.hpp"
#include "gpu/context.hpp"
#include "image/image.hpp"
#include "lighting/probe_lighting.hpp"

namespace pem {

// `maps` holds one shadow map per light of `lighting`, in order (none for no lights:
// covered pixels are then black). `shading` as for
// shade_unshadowed; the mirror (g = 1) is not shadowed.
Expected<Image> shade_lit(gpu::Context& ctx, const GBuffer& gbuffer, const CameraBasis& camera, const Image& probe,
                          const ProbeLighting& lighting, const ShadowMaps& maps, const UnshadowedShading& shading);

}  // namespace pem
