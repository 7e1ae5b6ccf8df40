#include "frame/shadow_pass.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/geometric.hpp>

#include "gpu/push_constants.hpp"
#include "gpu/raster_pipeline.hpp"
#include "shaders/shadow.frag.h"
#include "shaders/shadow.vert.h"

namespace pem {
namespace {

struct ShadowParams {
  float right[4];
  float up[4];
  float forward[4];
  float origin[4];
  uint32_t material[4];
};

}  // namespace

ShadowFrame fit_shadow_frame(const Bounds& bounds, const glm::dvec3& toward_light) {
  ShadowFrame f;
  f.forward = -glm::normalize(toward_light);
  const glm::dvec3 helper = std::abs(f.forward.y) < 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0);
  f.right = glm::normalize(glm::cross(helper, f.forward));
  f.up = glm::cross(f.forward, f.right);
  const glm::dvec3 lo(bounds.min), hi(bounds.max);
  const glm::dvec3 centre = 0.5 * (lo + hi);
  glm::dvec3 extent_min(1e300), extent_max(-1e300);
  for (int i = 0; i < 8; ++i) {
    const glm::dvec3 corner((i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z);
    const glm::dvec3 d = corner - centre;
    const glm::dvec3 p(glm::dot(d, f.right), glm::dot(d, f.up), glm::dot(d, f.forward));
    extent_min = glm::min(extent_min, p);
    extent_max = glm::max(extent_max, p);
  }
  // A margin keeps geometry on the box's faces off the clip planes.
  const double scale = std::max({extent_max.x - extent_min.x, extent_max.y - extent_min.y,
                                 extent_max.z - extent_min.z, 1e-30});
  const double margin = 1e-3 * scale;
  f.half_width = std::max(-extent_min.x, extent_max.x) + margin;
  f.half_height = std::max(-extent_min.y, extent_max.y) + margin;
  f.depth_range = extent_max.z - extent_min.z + 2 * margin;
  f.origin = centre + (extent_min.z - margin) * f.forward;
  return f;
}

Expected<ShadowMaps> render_shadow_maps(gpu::Context& ctx, const GpuMesh& mesh,
                                        const std::vector<glm::dvec3>& toward_light, uint32_t size,
                                        SurfaceInputs inputs) {
  ShadowMaps maps;
  maps.size = size;
  const VkDeviceSize map_bytes = VkDeviceSize(size) * size * sizeof(float);
  if (map_bytes > ctx.info().max_storage_buffer_range)
    return make_error(ErrorCode::LimitExceeded, "a shadow map of " + std::to_string(size) + "^2 exceeds the device's storage-buffer range");
  maps.maps_per_buffer = uint32_t(std::min<VkDeviceSize>(ctx.info().max_storage_buffer_range / map_bytes, 1u << 16));
  for (size_t first = 0; first < std::max<size_t>(toward_light.size(), 1); first += maps.maps_per_buffer) {
    const size_t count = std::clamp<size_t>(toward_light.size() - std::min(first, toward_light.size()), 1, maps.maps_per_buffer);
    PEM_TRY(depths, gpu::Buffer::create(ctx, count * map_bytes));
    maps.depths.push_back(std::move(depths));
  }
  if (toward_light.empty()) return maps;

  gpu::RasterPipelineDesc desc;
  desc.vertex_spirv = shadow_vert;
  desc.fragment_spirv = shadow_frag;
  desc.vertex_attributes = {VK_FORMAT_R32G32B32_SFLOAT, VK_FORMAT_R32G32B32A32_SFLOAT, VK_FORMAT_R32G32_SFLOAT,
                            VK_FORMAT_R32G32_SFLOAT};
  desc.depth_format = VK_FORMAT_D32_SFLOAT;
  desc.depth_compare = VK_COMPARE_OP_LESS;
  desc.push_constant_bytes = sizeof(ShadowParams);
  desc.storage_buffers = 3;
  PEM_TRY(pipeline, gpu::RasterPipeline::create(ctx, desc));
  PEM_TRY(targets, pipeline.make_targets(size, size));
  PEM_TRY(arena, gpu::DescriptorArena::create(ctx, 1, 3));

  const std::array<const gpu::Buffer*, 4> vertex{&mesh.positions, &mesh.colors, &mesh.uv0, &mesh.uv1};
  const std::array<const gpu::Buffer*, 3> storage{&mesh.materials, &mesh.textures, &mesh.texels};
  const float clear[4] = {0, 0, 0, 0};
  for (size_t i = 0; i < toward_light.size(); ++i) {
    const ShadowFrame f = fit_shadow_frame(mesh.bounds, toward_light[i]);
    maps.frames.push_back(f);
    ShadowParams params{};
    gpu::store_vec4(params.right, f.right, 1.0 / f.half_width);
    gpu::store_vec4(params.up, f.up, 1.0 / f.half_height);
    gpu::store_vec4(params.forward, f.forward, 1.0 / f.depth_range);
    gpu::store_vec4(params.origin, f.origin, 1.0);
    std::vector<ShadowParams> per_draw(mesh.primitives.size(), params);
    std::vector<gpu::DrawRange> draws;
    for (size_t d = 0; d < mesh.primitives.size(); ++d) {
      per_draw[d].material[0] = mesh.primitives[d].material;
      per_draw[d].material[1] = inputs == SurfaceInputs::MetallicRoughness ? 1u : 0u;
      draws.push_back({mesh.primitives[d].first_index, mesh.primitives[d].index_count, gpu::push_bytes(per_draw[d])});
    }
    Status recorded = ok_status();
    const gpu::Buffer& target = maps.depths[i / maps.maps_per_buffer];
    const VkDeviceSize offset = VkDeviceSize(i % maps.maps_per_buffer) * map_bytes;
    PEM_CHECK(ctx.submit_and_wait([&](VkCommandBuffer cmd) {
      recorded = pipeline.record(cmd, arena, targets, vertex, mesh.indices, storage, draws, clear, 1.0f);
      if (recorded.ok()) targets.depth.record_copy_to(cmd, target.handle(), offset);
    }));
    PEM_CHECK(recorded);
  }
  return maps;
}

}  // namespace pem
