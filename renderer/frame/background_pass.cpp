#include "frame/background_pass.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <span>
#include <string>

#include "frame/background_params.hpp"
#include "frame/frame_bands.hpp"
#include "gpu/buffer.hpp"
#include "gpu/compute_kernel.hpp"
#include "gpu/probe_buffers.hpp"
#include "shaders/background.comp.h"

namespace pem {

Expected<Image> render_background(gpu::Context& ctx, const Image& probe, Degrees rotation, const CameraBasis& camera) {
  if (probe.empty() || probe.channels != 3)
    return make_error(ErrorCode::InvalidArgument, "background pass needs a non-empty RGB probe");
  BackgroundParams params{};
  params.right = glm::vec4(glm::vec3(camera.right), float(camera.tan_half_x));
  params.up = glm::vec4(glm::vec3(camera.up), float(camera.tan_half_y));
  params.forward = glm::vec3(camera.forward);
  params.frame_size = {camera.width, camera.height};
  params.probe_size = {probe.width, probe.height};
  const double r = rotation.value * std::numbers::pi / 180.0;
  params.rotation = glm::vec2(float(std::cos(r)), float(std::sin(r)));

  PEM_TRY(kernel, ctx.kernel(background_comp, 5, sizeof(BackgroundParams)));
  PEM_TRY(texels, gpu::upload_probe(ctx, probe));
  params.floats_per_probe_buffer = texels.floats_per_buffer();
  // In bands of rows (frame/frame_bands.hpp).
  const VkDeviceSize row_bytes = VkDeviceSize(camera.width) * 4 * sizeof(float);
  PEM_TRY(band_rows, frame_band_rows(ctx, camera.width, camera.height, 4 * sizeof(float)));
  PEM_TRY(frame, gpu::Buffer::create(ctx, band_rows * row_bytes));
  Image out = Image::make(camera.width, camera.height, 4);
  for (uint32_t first_row = 0; first_row < camera.height; first_row += band_rows) {
    const uint32_t rows = std::min(band_rows, camera.height - first_row);
    PEM_TRY(arena, gpu::DescriptorArena::create(ctx, 1, 5));
    params.first_row = first_row;
    Status recorded = ok_status();
    PEM_CHECK(ctx.submit_and_wait([&](VkCommandBuffer cmd) {
      const auto probe_bindings = texels.bindings();
      const std::array<const gpu::Buffer*, 5> bindings{probe_bindings[0], probe_bindings[1], probe_bindings[2],
                                                       probe_bindings[3], &frame};
      recorded = kernel->record(cmd, arena, bindings, gpu::push_bytes(params), (camera.width + 7) / 8, (rows + 7) / 8);
    }));
    PEM_CHECK(recorded);
    const size_t floats = size_t(rows) * camera.width * 4;
    PEM_CHECK(frame.download(
        std::as_writable_bytes(std::span<float>(out.pixels.data() + size_t(first_row) * camera.width * 4, floats))));
  }
  return out;
}

}  // namespace pem
