#include "frame/shadow_pass.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/geometric.hpp>

#include "frame/depth_bounds.hpp"
#include "frame/shadow_params.hpp"
#include "gpu/raster_pipeline.hpp"
#include "shaders/shadow.frag.h"
#include "shaders/shadow_depth.vert.h"
#include "shaders/shadow.vert.h"

namespace pem {
namespace {

// Enough work per submission to keep the device busy between the host's waits, little
// enough that one submission stays well inside a driver's timeout on a software rasteriser.
constexpr uint64_t kTrianglesPerSubmit = uint64_t(1) << 24;

uint64_t mesh_triangles(const GpuMesh& mesh) {
  uint64_t n = 0;
  for (const Primitive& p : mesh.primitives) n += p.index_count / 3;
  return n;
}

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
                                        SurfaceInputs inputs, bool depth_bounds) {
  ShadowMaps maps;
  maps.size = size;
  const VkDeviceSize map_bytes = VkDeviceSize(size) * size * sizeof(float);
  if (map_bytes > ctx.info().max_storage_buffer_range)
    return make_error(ErrorCode::LimitExceeded, "a shadow map of " + std::to_string(size) + "^2 exceeds the device's storage-buffer range");
  maps.maps_per_buffer = uint32_t(std::min<VkDeviceSize>(ctx.info().max_storage_buffer_range / map_bytes, 65535u));
  for (size_t first = 0; first < std::max<size_t>(toward_light.size(), 1); first += maps.maps_per_buffer) {
    const size_t count = std::clamp<size_t>(toward_light.size() - std::min(first, toward_light.size()), 1, maps.maps_per_buffer);
    PEM_TRY(depths, gpu::Buffer::create(ctx, count * map_bytes));
    maps.depths.push_back(std::move(depths));
  }
  if (toward_light.empty()) return maps;

  // Only a material that can cut its surface out needs the fragment stage; without one the
  // rasteriser writes depth alone, from positions alone.
  const bool cut_outs =
      inputs == SurfaceInputs::MetallicRoughness &&
      std::any_of(mesh.primitives.begin(), mesh.primitives.end(), [&](const Primitive& p) {
        return p.material < mesh.alpha_modes.size() && mesh.alpha_modes[p.material] != AlphaMode::Opaque;
      });
  gpu::RasterPipelineDesc desc;
  desc.depth_format = VK_FORMAT_D32_SFLOAT;
  desc.depth_compare = VK_COMPARE_OP_LESS;
  desc.push_constant_bytes = sizeof(ShadowParams);
  std::vector<const gpu::Buffer*> vertex{&mesh.positions};
  std::vector<const gpu::Buffer*> storage;
  if (cut_outs) {
    desc.vertex_spirv = shadow_vert;
    desc.fragment_spirv = shadow_frag;
    desc.vertex_attributes = {VK_FORMAT_R32G32B32_SFLOAT, VK_FORMAT_R32G32B32A32_SFLOAT, VK_FORMAT_R32G32_SFLOAT,
                              VK_FORMAT_R32G32_SFLOAT};
    desc.storage_buffers = kMaterialBufferCount;
    vertex = {&mesh.positions, &mesh.colors, &mesh.uv0, &mesh.uv1};
    const auto bound = mesh.material_buffers();
    storage.assign(bound.begin(), bound.end());
  } else {
    desc.vertex_spirv = shadow_depth_vert;
    desc.vertex_attributes = {VK_FORMAT_R32G32B32_SFLOAT};
  }
  PEM_TRY(pipeline, gpu::RasterPipeline::create(ctx, desc));
  PEM_TRY(targets, pipeline.make_targets(size, size));
  // One descriptor set per map: a pool holds no more sets than it was made for.
  const uint32_t sets = uint32_t(toward_light.size());
  PEM_TRY(arena, gpu::DescriptorArena::create(ctx, sets, kMaterialBufferCount * sets));

  // Several maps per submission, as many as keep one submission near kTrianglesPerSubmit.
  const uint64_t triangles = std::max<uint64_t>(mesh_triangles(mesh), 1);
  const size_t per_submit = size_t(std::clamp<uint64_t>(kTrianglesPerSubmit / triangles, 1, 64));
  std::vector<std::vector<ShadowParams>> per_draw(toward_light.size());
  std::vector<std::vector<gpu::DrawRange>> draws(toward_light.size());
  for (size_t i = 0; i < toward_light.size(); ++i) {
    const ShadowFrame f = fit_shadow_frame(mesh.bounds, toward_light[i]);
    maps.frames.push_back(f);
    ShadowParams params{};
    params.right = glm::vec3(f.right);
    params.inv_half_width = float(1.0 / f.half_width);
    params.up = glm::vec3(f.up);
    params.inv_half_height = float(1.0 / f.half_height);
    params.forward = glm::vec3(f.forward);
    params.inv_depth_range = float(1.0 / f.depth_range);
    params.origin = glm::vec3(f.origin);
    per_draw[i].assign(mesh.primitives.size(), params);
    for (size_t d = 0; d < mesh.primitives.size(); ++d) {
      per_draw[i][d].material = mesh.primitives[d].material;
      per_draw[i][d].metallic_roughness = inputs == SurfaceInputs::MetallicRoughness ? 1u : 0u;
      draws[i].push_back(
          {mesh.primitives[d].first_index, mesh.primitives[d].index_count, gpu::push_bytes(per_draw[i][d])});
    }
  }
  const float clear[4] = {0, 0, 0, 0};
  for (size_t first = 0; first < toward_light.size(); first += per_submit) {
    const size_t last = std::min(first + per_submit, toward_light.size());
    Status recorded = ok_status();
    PEM_CHECK(ctx.submit_and_wait([&](VkCommandBuffer cmd) {
      for (size_t i = first; i < last && recorded.ok(); ++i) {
        recorded = pipeline.record(cmd, arena, targets, vertex, mesh.indices, storage, draws[i], clear, 1.0f);
        const VkDeviceSize offset = VkDeviceSize(i % maps.maps_per_buffer) * map_bytes;
        if (recorded.ok()) targets.depth.record_copy_to(cmd, maps.depths[i / maps.maps_per_buffer].handle(), offset);
      }
    }));
    PEM_CHECK(recorded);
  }
  if (!depth_bounds) return maps;
  PEM_TRY(bounds, build_depth_bounds(ctx, maps.depths, toward_light.size(), maps.maps_per_buffer, size));
  maps.bounds = std::move(bounds);
  return maps;
}

}  // namespace pem
