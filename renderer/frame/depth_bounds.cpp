#include "frame/depth_bounds.hpp"

#include <algorithm>
#include <array>
#include <string>


#include "gpu/compute_kernel.hpp"
#include "shaders/depth_bounds.comp.h"

namespace pem {

DepthBoundsLayout depth_bounds_layout(uint32_t map_size) {
  DepthBoundsLayout layout{};
  layout.first_level = kFirstDepthBoundsLevel;
  layout.level[0] = glm::uvec4(0, map_size, 0, 0);
  uint32_t offset = 0;
  for (uint32_t k = kFirstDepthBoundsLevel; k < kMaxDepthBoundsLevels; ++k) {
    const uint32_t block = 1u << k, size = (map_size + block - 1) / block;
    layout.level[k] = glm::uvec4(offset, size, 0, 0);
    layout.levels = k;
    offset += size * size;
    if (size == 1) break;
  }
  layout.pyramid_texels = offset;
  return layout;
}

Expected<std::vector<gpu::Buffer>> build_depth_bounds(gpu::Context& ctx, const std::vector<gpu::Buffer>& depths,
                                                      size_t maps, uint32_t maps_per_buffer, uint32_t map_size) {
  const DepthBoundsLayout layout = depth_bounds_layout(map_size);
  std::vector<gpu::Buffer> pyramids;
  if (maps == 0) return pyramids;
  PEM_TRY(kernel, ctx.kernel(depth_bounds_comp, 2, sizeof(DepthBoundsParams)));
  const uint32_t levels = layout.levels - layout.first_level + 1;
  PEM_TRY(arena, gpu::DescriptorArena::create(ctx, uint32_t(depths.size() * levels), uint32_t(2 * depths.size() * levels)));
  for (size_t b = 0; b < depths.size(); ++b) {
    const size_t count = std::min<size_t>(maps - std::min(maps, b * maps_per_buffer), maps_per_buffer);
    if (count == 0) break;
    PEM_TRY(pyramid, gpu::Buffer::create(ctx, count * layout.pyramid_texels * sizeof(DepthPlane)));
    pyramids.push_back(std::move(pyramid));
  }
  Status recorded = ok_status();
  PEM_CHECK(ctx.submit_and_wait([&](VkCommandBuffer cmd) {
    for (size_t b = 0; b < pyramids.size() && recorded.ok(); ++b) {
      const size_t count = std::min<size_t>(maps - b * maps_per_buffer, maps_per_buffer);
      for (uint32_t k = layout.first_level; k <= layout.levels && recorded.ok(); ++k) {
        DepthBoundsParams p{};
        p.map_size = map_size;
        p.block = 1u << k;
        p.source_size = k > layout.first_level ? layout.level[k - 1].y : 0;
        p.target_size = layout.level[k].y;
        p.source_offset = k > layout.first_level ? layout.level[k - 1].x : 0;
        p.target_offset = layout.level[k].x;
        p.pyramid_texels = layout.pyramid_texels;
        p.from_map = k == layout.first_level ? 1u : 0u;
        p.maps = uint32_t(count);
        const std::array<const gpu::Buffer*, 2> bindings{&depths[b], &pyramids[b]};
        const uint32_t groups = (p.target_size + 7) / 8;
        recorded = kernel->record(cmd, arena, bindings, gpu::push_bytes(p), groups, groups, uint32_t(count));
      }
    }
  }));
  PEM_CHECK(recorded);
  return pyramids;
}

}  // namespace pem
