#pragma once
// Which lights can reach what the camera sees. Every lobe of the shading model lies in the
// hemisphere around its lookup direction r' = normalize(a n + b r), a, b >= 0, so a light
// whose whole region lies below both n's and r's horizons at every covered pixel adds
// nothing: it gets no shadow map and no lookups; one that no pixel of a tile reaches costs
// the tile no lookups. The test runs on the device over the G-buffer; only a bit per light
// comes back.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "core/expected.hpp"
#include "core/units.hpp"
#include "frame/camera.hpp"
#include "frame/gbuffer_pass.hpp"
#include "gpu/buffer.hpp"
#include "gpu/context.hpp"
#include "probe/median_cut.hpp"

namespace pem {

// shaders/light_cone.glsl, in probe space.
struct LightCone {
  glm::vec3 toward_light;  // unit
  float min_dot;           // -sin(half-angle); below -1 where the cone passes the hemisphere
};
static_assert(sizeof(LightCone) == 16);
static_assert(offsetof(LightCone, min_dot) == 12);

// Each light's cone: its region's radius, widened by half a level-0 texel's diagonal and
// the fast filter's blur past the region's edge (level 0 `base_width` texels wide).
std::vector<LightCone> light_cones(const std::vector<Light>& lights, uint32_t base_width);

// The lights that reach what the camera sees, in all and per 8 x 8 tile: a light reaches
// a pixel where its cone holds the pixel's normal or mirror direction.
struct LightTiles {
  std::vector<bool> reaches;  // per light of the culled set
  gpu::Buffer buffer;         // shaders/light_tiles.glsl's LightTiles, on the device
};

// Culls `cones` (in probe space, the probe turned by `rotation`) against the covered
// pixels of `gbuffer` seen from `camera`.
Expected<LightTiles> lights_reaching_surfaces(gpu::Context& ctx, const GBuffer& gbuffer, const CameraBasis& camera,
                                              Degrees rotation, const std::vector<LightCone>& cones);

// Names the frame's lights for the shading pass: `kept`, the index in the culled set of
// each light the frame shades, ascending.
Status name_frame_lights(LightTiles& tiles, const std::vector<uint32_t>& kept);

// A LightTiles buffer without masks: the shading pass then looks every light up.
Expected<gpu::Buffer> every_light_needed(gpu::Context& ctx);

}  // namespace pem
