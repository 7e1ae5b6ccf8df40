#include "frame/shading_pass.hpp"

#include <cmath>
#include <numbers>
#include <vector>

#include "gpu/buffer.hpp"
#include "gpu/compute_kernel.hpp"
#include "gpu/push_constants.hpp"
#include "shaders/shade_unshadowed.comp.h"

namespace pem {
namespace {

struct ShadeParams {
  float eye[4];
  float right[4];
  float up[4];
  float shading[4];
  float background[4];
  uint32_t size[4];
  uint32_t levels[4];
};

}  // namespace

Expected<LevelBlend> blend_levels(const PemStack& stack, Glossiness g) {
  std::vector<double> variance;
  std::vector<const PemLevel*> built;
  for (const PemLevel& level : stack.levels)
    if (level.built()) {
      variance.push_back(pem_blend_variance(level.glossiness, level.height));
      built.push_back(&level);
    }
  if (built.empty()) return make_error(ErrorCode::Internal, "the PEM stack has no built level");
  const PemBlend blend = pem_blend(variance, g);
  return LevelBlend{built[blend.lower], built[blend.upper], blend.t};
}

Expected<Image> shade_unshadowed(gpu::Context& ctx, const GBuffer& gbuffer, const CameraBasis& camera,
                                 const Image& probe, const PemStack& whole_probe, const ShadingOptions& shading) {
  if (probe.empty() || probe.channels != 3) return make_error(ErrorCode::InvalidArgument, "shading needs an RGB probe");
  PEM_TRY(blend, blend_levels(whole_probe, shading.glossiness));
  const Image level_a = pem_level_image(*blend.lower);
  const Image level_b = pem_level_image(*blend.upper);

  ShadeParams params{};
  gpu::store_vec4(params.eye, camera.position, 1.0);
  gpu::store_vec4(params.right, camera.right, camera.tan_half_x);
  gpu::store_vec4(params.up, camera.up, camera.tan_half_y);
  const double r = shading.rotation.value * std::numbers::pi / 180.0;
  params.shading[0] = float(shading.glossiness.value);
  params.shading[1] = float(blend.t);
  params.shading[2] = float(std::cos(r));
  params.shading[3] = float(std::sin(r));
  for (int c = 0; c < 3; ++c) params.background[c] = shading.background_colour[size_t(c)];
  params.background[3] = float(int(shading.background));
  params.size[0] = camera.width;
  params.size[1] = camera.height;
  params.size[2] = probe.width;
  params.size[3] = probe.height;
  params.levels[0] = level_a.width;
  params.levels[1] = level_a.height;
  params.levels[2] = level_b.width;
  params.levels[3] = level_b.height;

  const size_t pixels = size_t(camera.width) * camera.height;
  PEM_TRY(kernel, gpu::ComputeKernel::create(ctx, shade_unshadowed_comp, 7, sizeof(ShadeParams)));
  PEM_TRY(position, gpu::Buffer::create(ctx, pixels * 16));
  PEM_TRY(normal, gpu::Buffer::create(ctx, pixels * 16));
  PEM_TRY(albedo, gpu::Buffer::create(ctx, pixels * 16));
  PEM_TRY(a, gpu::upload_buffer(ctx, std::span<const float>(level_a.pixels)));
  PEM_TRY(b, gpu::upload_buffer(ctx, std::span<const float>(level_b.pixels)));
  PEM_TRY(texels, gpu::upload_buffer(ctx, std::span<const float>(probe.pixels)));
  PEM_TRY(frame, gpu::Buffer::create(ctx, pixels * 16));
  PEM_TRY(arena, gpu::DescriptorArena::create(ctx, 1, 7));
  Status recorded = ok_status();
  PEM_CHECK(ctx.submit_and_wait([&](VkCommandBuffer cmd) {
    gbuffer.targets.colors[0].record_copy_to(cmd, position.handle());
    gbuffer.targets.colors[1].record_copy_to(cmd, normal.handle());
    gbuffer.targets.colors[2].record_copy_to(cmd, albedo.handle());
    const std::array<const gpu::Buffer*, 7> bindings{&position, &normal, &albedo, &a, &b, &texels, &frame};
    recorded = kernel.record(cmd, arena, bindings, gpu::push_bytes(params), (camera.width + 7) / 8,
                             (camera.height + 7) / 8);
  }));
  PEM_CHECK(recorded);
  Image out = Image::make(camera.width, camera.height, 4);
  PEM_CHECK(frame.download(std::as_writable_bytes(std::span<float>(out.pixels))));
  return out;
}

}  // namespace pem
