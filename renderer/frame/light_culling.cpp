#include "frame/light_culling.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <span>
#include <string>

#include "frame/frame_bands.hpp"
#include "frame/light_reach_params.hpp"
#include "gpu/buffer.hpp"
#include "gpu/compute_kernel.hpp"
#include "shaders/light_reach.comp.h"

namespace pem {

std::vector<LightCone> light_cones(const std::vector<Light>& lights, uint32_t base_width) {
  const double margin = 2.0 * std::numbers::pi / std::max(1u, base_width / 2);
  std::vector<LightCone> cones;
  for (const Light& l : lights) {
    const double half = l.angular_radius + margin;
    const Direction& d = l.direction;
    cones.push_back({glm::vec3(float(d.x), float(d.y), float(d.z)),
                     half >= std::numbers::pi / 2 ? -2.0f : float(-std::sin(half))});
  }
  return cones;
}

Expected<LightTiles> lights_reaching_surfaces(gpu::Context& ctx, const GBuffer& gbuffer, const CameraBasis& camera,
                                              Degrees rotation, const std::vector<LightCone>& cones) {
  LightTiles out;
  if (cones.empty()) {
    PEM_TRY(buffer, every_light_needed(ctx));
    out.buffer = std::move(buffer);
    return out;
  }
  const uint32_t words = uint32_t((cones.size() + 31) / 32);
  const size_t tiles = size_t((camera.width + 7) / 8) * ((camera.height + 7) / 8);
  // light_tiles.glsl's layout: words per tile, where the masks start, the frame's lights.
  const uint32_t masks = 2 + uint32_t(cones.size());
  const size_t tile_words = size_t(masks) + tiles * words;
  if (tile_words * 4 > ctx.info().max_storage_buffer_range)
    return make_error(ErrorCode::LimitExceeded, "the light masks of a " + std::to_string(camera.width) + " x " +
                                                    std::to_string(camera.height) + " frame with " +
                                                    std::to_string(cones.size()) +
                                                    " lights exceed the device's storage-buffer range");
  std::vector<uint32_t> initial(tile_words, 0u);
  initial[0] = words;
  initial[1] = masks;
  PEM_TRY(tile_buffer, gpu::upload_buffer(ctx, std::span<const uint32_t>(initial)));
  PEM_TRY(cone_buffer, gpu::upload_buffer(ctx, std::span<const LightCone>(cones)));
  PEM_TRY(reached, gpu::upload_buffer(ctx, std::span<const uint32_t>(std::vector<uint32_t>(words, 0u))));
  constexpr uint32_t kBindings = 5;
  PEM_TRY(kernel, ctx.kernel(light_reach_comp, kBindings, sizeof(LightReachParams)));
  PEM_TRY(band_rows, frame_band_rows(ctx, camera.width, camera.height, 16));
  const VkDeviceSize row_bytes = VkDeviceSize(camera.width) * 16;
  std::array<gpu::Buffer, 2> targets;  // position + coverage, shading normal
  for (gpu::Buffer& target : targets) {
    PEM_TRY(buffer, gpu::Buffer::create(ctx, band_rows * row_bytes));
    target = std::move(buffer);
  }
  LightReachParams params{};
  params.eye = glm::vec4(glm::vec3(camera.position), 1.0f);
  const double r = rotation.value * std::numbers::pi / 180.0;
  params.rotation = glm::vec2(float(std::cos(r)), float(std::sin(r)));
  params.frame_size = {camera.width, camera.height};
  params.light_count = uint32_t(cones.size());
  for (uint32_t first_row = 0; first_row < camera.height; first_row += band_rows) {
    const uint32_t rows = std::min(band_rows, camera.height - first_row);
    PEM_TRY(arena, gpu::DescriptorArena::create(ctx, 1, kBindings));
    Status recorded = ok_status();
    params.first_row = first_row;
    PEM_CHECK(ctx.submit_and_wait([&](VkCommandBuffer cmd) {
      for (size_t t = 0; t < targets.size(); ++t)
        gbuffer.targets.colors[t].record_copy_to(cmd, targets[t].handle(), 0, first_row, rows);
      const std::array<const gpu::Buffer*, kBindings> bindings{&targets[0], &targets[1], &cone_buffer, &reached,
                                                               &tile_buffer};
      recorded = kernel->record(cmd, arena, bindings, gpu::push_bytes(params), (camera.width + 7) / 8, (rows + 7) / 8);
    }));
    PEM_CHECK(recorded);
  }
  PEM_TRY(bits, reached.download_as<uint32_t>(words));
  out.reaches.resize(cones.size());
  for (size_t i = 0; i < cones.size(); ++i) out.reaches[i] = (bits[i / 32] >> (i % 32)) & 1u;
  out.buffer = std::move(tile_buffer);
  return out;
}

Status name_frame_lights(LightTiles& tiles, const std::vector<uint32_t>& kept) {
  if (kept.empty()) return ok_status();
  for (size_t i = 0; i < kept.size(); ++i)
    if (kept[i] >= tiles.reaches.size() || (i > 0 && kept[i] <= kept[i - 1]))
      return make_error(ErrorCode::Internal, "the frame's lights are not an ascending subset of the culled set");
  return tiles.buffer.upload(std::as_bytes(std::span<const uint32_t>(kept)), 2 * sizeof(uint32_t));
}

Expected<gpu::Buffer> every_light_needed(gpu::Context& ctx) {
  const std::vector<uint32_t> none(4, 0u);
  return gpu::upload_buffer(ctx, std::span<const uint32_t>(none));
}

}  // namespace pem
