#include "probe/probe_energy.hpp"

#include <array>
#include <span>
#include <string>

#include "gpu/buffer.hpp"
#include "gpu/compute_kernel.hpp"
#include "probe/equirect.hpp"
#include "probe/probe_energy_params.hpp"
#include "shaders/probe_energy_rows.comp.h"
#include "shaders/probe_energy_total.comp.h"

namespace pem {

RadiantEnergy probe_energy_cpu(const Image& probe) {
  RadiantEnergy total{0.0};
  for (uint32_t y = 0; y < probe.height; ++y) {
    glm::dvec3 row{0.0};
    for (uint32_t x = 0; x < probe.width; ++x) {
      const float* p = probe.at(x, y);
      row += glm::dvec3(p[0], p[1], p[2]);
    }
    total += row * texel_solid_angle(y, probe.width, probe.height);
  }
  return total;
}

Expected<RadiantEnergy> probe_energy_gpu(gpu::Context& ctx, const Image& probe) {
  if (probe.empty() || probe.channels != 3)
    return make_error(ErrorCode::InvalidArgument, "probe energy needs a non-empty RGB image");
  const ProbeEnergyRowsParams row_params{probe.width, probe.height};
  const ProbeEnergyTotalParams total_params{probe.height};

  PEM_TRY(rows_kernel, ctx.kernel(probe_energy_rows_comp, 2, sizeof(ProbeEnergyRowsParams)));
  PEM_TRY(total_kernel, ctx.kernel(probe_energy_total_comp, 2, sizeof(ProbeEnergyTotalParams)));
  PEM_TRY(texels, gpu::upload_buffer(ctx, std::span<const float>(probe.pixels)));
  PEM_TRY(rows, gpu::Buffer::create(ctx, probe.height * 4 * sizeof(float)));
  PEM_TRY(total, gpu::Buffer::create(ctx, 4 * sizeof(float)));
  PEM_TRY(arena, gpu::DescriptorArena::create(ctx, 2, 4));

  Status recorded = ok_status();
  PEM_CHECK(ctx.submit_and_wait([&](VkCommandBuffer cmd) {
    const std::array<const gpu::Buffer*, 2> row_bindings{&texels, &rows};
    const std::array<const gpu::Buffer*, 2> total_bindings{&rows, &total};
    recorded = rows_kernel->record(cmd, arena, row_bindings, gpu::push_bytes(row_params), probe.height);
    if (recorded.ok()) recorded = total_kernel->record(cmd, arena, total_bindings, gpu::push_bytes(total_params), 1);
  }));
  PEM_CHECK(recorded);
  PEM_TRY(sum, total.download_as<float>(4));
  return RadiantEnergy{sum[0], sum[1], sum[2]};
}

}  // namespace pem
