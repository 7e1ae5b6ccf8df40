#pragma once
// Shading with visibility per light: each material term is Σ_i VIS_i x PEM_i(r', g), for
// the metallic-roughness model (shading/material_model.hpp) or the overrides' uniform g.
#include <array>
#include <vector>

#include "core/background.hpp"
#include "core/expected.hpp"
#include "core/units.hpp"
#include "frame/camera.hpp"
#include "frame/device_lighting.hpp"
#include "frame/gbuffer_pass.hpp"
#include "frame/shadow_pass.hpp"
#include "gpu/context.hpp"
#include "image/image.hpp"
#include "lighting/probe_lighting.hpp"

namespace pem {

struct ShadingOptions {
  // BaseColour (the overrides): albedo x the term at `glossiness`. MetallicRoughness: the
  // model of shading/material_model.hpp; `glossiness` is then unused.
  SurfaceInputs inputs = SurfaceInputs::BaseColour;
  Glossiness glossiness{0.0};
  Degrees rotation{0.0};
  Background background = Background::Probe;
  std::array<float, 3> background_colour{0, 0, 0};
  // The glossiness the G-buffer's materials reach: only the stack levels this range needs
  // (pem_needed_levels) go to the device, so stacks built with more levels (a batch's, one
  // build for every scene) cost a frame no more than stacks built for it.
  double min_glossiness = 0.0;
  double max_glossiness = 1.0;
  // Receivers whose whole filter footprint the maps' depth pyramids decide skip the filter
  // (frame/depth_bounds.hpp), where the maps have pyramids; false filters every one. The
  // frame is the same.
  bool depth_bounds = true;
};

// `maps` holds one shadow map per light of `lighting`, in order (none for no lights:
// covered pixels are then black, or their emission). The stacks must hold the levels for
// every g the G-buffer's materials need; the overrides' mirror (g = 1) is not shadowed.
// `probe`: the probe at full resolution (mirror lookups and the background).
// `traced_visibility`, where given, holds VIS_i per pixel and light (pixel-major, pixels ×
// lights, reference/region_visibility.hpp) and replaces the maps, which must then be empty.
// `light_tiles`, where given, says which lights each tile needs (frame/light_culling.hpp,
// named with the frame's lights); without it every tile looks every light up.
Expected<Image> shade_lit(gpu::Context& ctx, const GBuffer& gbuffer, const CameraBasis& camera, const Image& probe,
                          const ProbeLighting& lighting, const ShadowMaps& maps, const ShadingOptions& shading,
                          const std::vector<float>* traced_visibility = nullptr,
                          const gpu::Buffer* light_tiles = nullptr);

// The same with the probe and the stacks already on the device (upload_lighting with the
// options' glossiness range), as a session keeps them between frames.
Expected<Image> shade_lit(gpu::Context& ctx, const GBuffer& gbuffer, const CameraBasis& camera,
                          const DeviceLighting& lighting, const ShadowMaps& maps, const ShadingOptions& shading,
                          const std::vector<float>* traced_visibility = nullptr,
                          const gpu::Buffer* light_tiles = nullptr);

}  // namespace pem
