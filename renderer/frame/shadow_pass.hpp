#pragma once
// One orthographic depth map per light, looking along the light's direction and fitted
// to the scene's bounds: VIS_i(x) compares x's depth in map i with the nearest blocker.
// Every triangle casts, whichever way it faces (spec/conventions.md).
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "core/expected.hpp"
#include "frame/gbuffer_pass.hpp"
#include "frame/gpu_mesh.hpp"
#include "gpu/buffer.hpp"
#include "gpu/context.hpp"
#include "probe/median_cut.hpp"

namespace pem {

// The light's orthographic frame, as shaders/shadow.vert and the shading pass use it.
struct ShadowFrame {
  glm::dvec3 right, up, forward;  // forward: from the light into the scene
  glm::dvec3 origin;              // centre of the near face
  double half_width = 1, half_height = 1, depth_range = 1;
};

// `toward_light`: unit direction from the scene to the light, in world space.
ShadowFrame fit_shadow_frame(const Bounds& bounds, const glm::dvec3& toward_light);

struct ShadowMaps {
  uint32_t size = 0;                 // each map is size x size
  std::vector<ShadowFrame> frames;   // one per map
  // Per map, the radiance-weighted angular spread of its light (radians, probe/light_spread.hpp):
  // the width of its soft shadow. Absent: hard shadows.
  std::vector<double> spread;
  // Every map's depths, map after map, row 0 first, in buffers of `maps_per_buffer` maps
  // each, so no buffer exceeds the device's storage-buffer range.
  std::vector<gpu::Buffer> depths;
  uint32_t maps_per_buffer = 1;
  // Beside each buffer of maps, their depth pyramids (frame/depth_bounds.hpp), if made.
  std::vector<gpu::Buffer> bounds;
};

// Renders one map per entry of `toward_light`. With the metallic-roughness inputs, alpha
// cut-outs cast no shadow (the overrides make every surface opaque). depth_bounds: the
// maps' depth pyramids too, for shading that skips the receivers they decide.
Expected<ShadowMaps> render_shadow_maps(gpu::Context& ctx, const GpuMesh& mesh,
                                        const std::vector<glm::dvec3>& toward_light, uint32_t size,
                                        SurfaceInputs inputs = SurfaceInputs::BaseColour, bool depth_bounds = false);

}  // namespace pem
