#include "frame/lit_shading_pass.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "frame/depth_bounds.hpp"
#include "frame/frame_bands.hpp"
#include "frame/light_culling.hpp"
#include "frame/light_frame.hpp"
#include "frame/shade_lit_params.hpp"
#include "gpu/buffer.hpp"
#include "gpu/compute_kernel.hpp"
#include "gpu/probe_buffers.hpp"
#include "shading/split_sum_table.hpp"
#include "shaders/shade_lit.comp.h"

namespace pem {
namespace {

// A light's frame for the shadow filter.
LightFrame light_frame(const ShadowFrame& f, double spread) {
  LightFrame lf{};
  lf.right = glm::vec3(f.right);
  lf.inv_half_width = float(1.0 / f.half_width);
  lf.up = glm::vec3(f.up);
  lf.inv_half_height = float(1.0 / f.half_height);
  lf.forward = glm::vec3(f.forward);
  lf.inv_depth_range = float(1.0 / f.depth_range);
  lf.origin = glm::vec3(f.origin);
  lf.spread = float(spread);
  return lf;
}

// The shadow filter's buffer: the maps' pyramid layout (none: levels 0), then each
// light's frame.
Expected<gpu::Buffer> upload_light_frames(gpu::Context& ctx, const ShadowMaps& maps, bool depth_bounds) {
  std::vector<LightFrame> lights;
  for (size_t i = 0; i < maps.frames.size(); ++i)
    lights.push_back(light_frame(maps.frames[i], i < maps.spread.size() ? maps.spread[i] : 0.0));
  PEM_TRY(buffer, gpu::Buffer::create(ctx, kLightFramesOffset + lights.size() * sizeof(LightFrame)));
  DepthBoundsLayout layout{};
  if (depth_bounds && !maps.depths.empty() && maps.bounds.size() == maps.depths.size())
    layout = depth_bounds_layout(maps.size);
  PEM_CHECK(buffer.upload(std::as_bytes(std::span<const DepthBoundsLayout>(&layout, 1))));
  if (!lights.empty()) PEM_CHECK(buffer.upload(std::as_bytes(std::span<const LightFrame>(lights)), kLightFramesOffset));
  return buffer;
}

// material_model.glsl's SplitSums: the table's (scale, bias) pairs, then the diffuse shares.
Expected<gpu::Buffer> upload_split_sum_tables(gpu::Context& ctx) {
  std::vector<float> packed;
  packed.reserve(2 * kSplitSumNodes * kSplitSumNodes + kSplitSumNodes);
  for (const auto& row : kSplitSumTable)
    for (const SplitSumEntry& e : row) packed.insert(packed.end(), {e.scale, e.bias});
  packed.insert(packed.end(), std::begin(kDiffuseUnderFresnel), std::end(kDiffuseUnderFresnel));
  return gpu::upload_buffer(ctx, std::span<const float>(packed));
}

}  // namespace

Expected<Image> shade_lit(gpu::Context& ctx, const GBuffer& gbuffer, const CameraBasis& camera, const Image& probe,
                          const ProbeLighting& lighting, const ShadowMaps& maps, const ShadingOptions& shading,
                          const std::vector<float>* traced_visibility, const gpu::Buffer* light_tiles) {
  PEM_TRY(device, upload_lighting(ctx, probe, lighting, shading.min_glossiness, shading.max_glossiness));
  return shade_lit(ctx, gbuffer, camera, device, maps, shading, traced_visibility, light_tiles);
}

Expected<Image> shade_lit(gpu::Context& ctx, const GBuffer& gbuffer, const CameraBasis& camera,
                          const DeviceLighting& lighting, const ShadowMaps& maps, const ShadingOptions& shading,
                          const std::vector<float>* traced_visibility, const gpu::Buffer* light_tiles) {
  const size_t pixels = size_t(camera.width) * camera.height;
  const size_t lights = lighting.lights;
  if (traced_visibility) {
    if (!maps.frames.empty())
      return make_error(ErrorCode::Internal, "shade_lit takes traced visibility or shadow maps, not both");
    if (traced_visibility->size() != pixels * lights)
      return make_error(ErrorCode::Internal, "shade_lit's traced visibility holds " +
                                                 std::to_string(traced_visibility->size()) +
                                                 " values, not pixels x lights = " + std::to_string(pixels * lights));
    // One storage buffer holds it all (the maps are split into several; this buffer is not).
    if (traced_visibility->size() * sizeof(float) > ctx.info().max_storage_buffer_range)
      return make_error(ErrorCode::LimitExceeded, "traced visibility of " + std::to_string(pixels) + " pixels x " +
                                                      std::to_string(lights) +
                                                      " lights exceeds the device's storage-buffer range");
  } else if (lights != maps.frames.size()) {
    return make_error(ErrorCode::Internal, "shade_lit needs one shadow map per light");
  }

  ShadeLitParams params{};
  params.eye = glm::vec4(glm::vec3(camera.position), 1.0f);
  params.right = glm::vec4(glm::vec3(camera.right), float(camera.tan_half_x));
  params.up = glm::vec4(glm::vec3(camera.up), float(camera.tan_half_y));
  const double r = shading.rotation.value * std::numbers::pi / 180.0;
  params.glossiness = float(shading.glossiness.value);
  params.rotation = glm::vec2(float(std::cos(r)), float(std::sin(r)));
  params.background = {shading.background_colour[0], shading.background_colour[1], shading.background_colour[2]};
  params.background_mode = uint32_t(shading.background);
  params.frame_size = {camera.width, camera.height};
  params.probe_size = {lighting.probe.width, lighting.probe.height};
  params.light_count = lighting.lights;
  params.shadow_map_size = maps.size;
  params.built_levels = lighting.built_levels;
  params.mode = shading.inputs == SurfaceInputs::MetallicRoughness ? 0u : 1u;

  constexpr uint32_t kBindings = 16 + gpu::kProbeBufferCount;
  PEM_TRY(kernel, ctx.kernel(shade_lit_comp, kBindings, sizeof(ShadeLitParams)));
  // The frame is shaded in bands of rows (frame/frame_bands.hpp).
  const VkDeviceSize row_bytes = VkDeviceSize(camera.width) * 16;
  PEM_TRY(band_rows, frame_band_rows(ctx, camera.width, camera.height, 16));
  std::array<gpu::Buffer, 6> targets;
  for (gpu::Buffer& target : targets) {
    PEM_TRY(buffer, gpu::Buffer::create(ctx, band_rows * row_bytes));
    target = std::move(buffer);
  }
  PEM_TRY(frame_buffer, upload_light_frames(ctx, maps, shading.depth_bounds));
  params.floats_per_probe_buffer = lighting.probe.floats_per_buffer();
  PEM_TRY(out, gpu::Buffer::create(ctx, band_rows * row_bytes));
  PEM_TRY(split_sums, upload_split_sum_tables(ctx));
  const std::vector<float> no_traced(1, 1.0f);
  const bool traced_given = traced_visibility && !traced_visibility->empty();
  PEM_TRY(traced, gpu::upload_buffer(ctx, std::span<const float>(traced_given ? *traced_visibility : no_traced)));
  gpu::Buffer every_light;
  if (!light_tiles) {
    PEM_TRY(placeholder, every_light_needed(ctx));
    every_light = std::move(placeholder);
    light_tiles = &every_light;
  }
  // A frame without lights (the mirror), or maps without pyramids, still binds buffers there.
  gpu::Buffer no_maps;
  if (maps.depths.empty() || maps.bounds.size() < maps.depths.size()) {
    PEM_TRY(placeholder, gpu::Buffer::create(ctx, 16));
    no_maps = std::move(placeholder);
  }
  // One dispatch per buffer of shadow maps; each after the first adds its lights' terms.
  // Traced visibility needs no maps: one dispatch takes every light.
  const uint32_t batches = std::max<uint32_t>(uint32_t(maps.depths.size()), 1);
  const uint32_t per_batch = traced_visibility ? std::max<uint32_t>(params.light_count, 1) : maps.maps_per_buffer;
  Image image = Image::make(camera.width, camera.height, 4);
  for (uint32_t first_row = 0; first_row < camera.height; first_row += band_rows) {
    const uint32_t rows = std::min(band_rows, camera.height - first_row);
    PEM_TRY(arena, gpu::DescriptorArena::create(ctx, batches, kBindings));
    Status recorded = ok_status();
    PEM_CHECK(ctx.submit_and_wait([&](VkCommandBuffer cmd) {
      for (size_t t = 0; t < targets.size(); ++t)
        gbuffer.targets.colors[t].record_copy_to(cmd, targets[t].handle(), 0, first_row, rows);
      for (uint32_t b = 0; b < batches && recorded.ok(); ++b) {
        const gpu::Buffer& depths = maps.depths.empty() ? no_maps : maps.depths[b];
        const gpu::Buffer& bounds = b < maps.bounds.size() ? maps.bounds[b] : no_maps;
        ShadeLitParams batch = params;
        batch.first_light = b * per_batch;
        batch.batch_lights = std::min(params.light_count - std::min(params.light_count, batch.first_light), per_batch);
        batch.flags = (b > 0 ? kShadeAdding : 0u) | (traced_visibility ? kShadeTraced : 0u);
        batch.first_row = first_row;
        const auto probe_bindings = lighting.probe.bindings();
        const std::array<const gpu::Buffer*, kBindings> bindings{
            &targets[0],       &targets[1],       &targets[2],          &targets[3],         &targets[4],
            &targets[5],       &depths,           &frame_buffer,        &lighting.pem_texels, &lighting.pem_table,
            &lighting.variances, &out,            probe_bindings[0],    probe_bindings[1],   probe_bindings[2],
            probe_bindings[3], &traced,           &bounds,              &split_sums,         light_tiles};
        recorded = kernel->record(cmd, arena, bindings, gpu::push_bytes(batch), (camera.width + 7) / 8, (rows + 7) / 8);
      }
    }));
    PEM_CHECK(recorded);
    const size_t floats = size_t(rows) * camera.width * 4;
    PEM_CHECK(out.download(
        std::as_writable_bytes(std::span<float>(image.pixels.data() + size_t(first_row) * camera.width * 4, floats))));
  }
  return image;
}

}  // namespace pem
