#include "frame/background_pass.hpp"

#include <array>
#include <cmath>
#include <numbers>
#include <span>

#include "gpu/buffer.hpp"
#include "gpu/compute_kernel.hpp"
#include "gpu/probe_buffers.hpp"
#include "gpu/push_constants.hpp"
#include "shaders/background.comp.h"

namespace pem {
namespace {

struct BackgroundParams {
  float right[4];
  float up[4];
  float forward[4];
  uint32_t size[4];
  float rotation[4];
  uint32_t probe[4];
};

}  // namespace

Expected<Image> render_background(gpu::Context& ctx, const Image& probe, Degrees rotation, const CameraBasis& camera) {
  if (probe.empty() || probe.channels != 3)
    return make_error(ErrorCode::InvalidArgument, "background pass needs a non-empty RGB probe");
  BackgroundParams params{};
  gpu::store_vec4(params.right, camera.right, camera.tan_half_x);
  gpu::store_vec4(params.up, camera.up, camera.tan_half_y);
  gpu::store_vec4(params.forward, camera.forward, 0.0);
  params.size[0] = camera.width;
  params.size[1] = camera.height;
  params.size[2] = probe.width;
  params.size[3] = probe.height;
  const double r = rotation.value * std::numbers::pi / 180.0;
  params.rotation[0] = float(std::cos(r));
  params.rotation[1] = float(std::sin(r));

  PEM_TRY(kernel, ctx.kernel(background_comp, 5, sizeof(BackgroundParams)));
  PEM_TRY(texels, gpu::upload_probe(ctx, probe));
  params.probe[0] = texels.floats_per_buffer();
  const size_t pixel_count = size_t(camera.width) * camera.height;
  PEM_TRY(frame, gpu::Buffer::create(ctx, pixel_count * 4 * sizeof(float)));
  PEM_TRY(arena, gpu::DescriptorArena::create(ctx, 1, 5));

  Status recorded = ok_status();
  PEM_CHECK(ctx.submit_and_wait([&](VkCommandBuffer cmd) {
    const auto probe_bindings = texels.bindings();
    const std::array<const gpu::Buffer*, 5> bindings{probe_bindings[0], probe_bindings[1], probe_bindings[2],
                                                     probe_bindings[3], &frame};
    recorded = kernel->record(cmd, arena, bindings, gpu::push_bytes(params), (camera.width + 7) / 8,
                             (camera.height + 7) / 8);
  }));
  PEM_CHECK(recorded);

  Image out = Image::make(camera.width, camera.height, 4);
  PEM_CHECK(frame.download(std::as_writable_bytes(std::span<float>(out.pixels))));
  return out;
}

}  // namespace pem
