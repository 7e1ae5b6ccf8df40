#include "frame/lit_shading_pass.hpp"

#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include <glm/vec4.hpp>

#include "gpu/buffer.hpp"
#include "gpu/compute_kernel.hpp"
#include "gpu/push_constants.hpp"
#include "shaders/shade_lit.comp.h"

namespace pem {
namespace {

struct LitParams {
  float eye[4];
  float right[4];
  float up[4];
  float shading[4];
  float background[4];
  uint32_t size[4];
  uint32_t counts[4];
};

// Appends a level's sparse texels; returns its (offset, width, height) and footprint rows.
std::array<glm::uvec4, 2> pack_level(const PemLevel& level, std::vector<float>& texels) {
  const glm::uvec4 header(uint32_t(texels.size()), level.width, level.height, 0u);
  texels.insert(texels.end(), level.rgb.begin(), level.rgb.end());
  const TexelRect& fp = level.footprint;
  const glm::uvec4 footprint(fp.x0, fp.y0, level.built() ? fp.x1 - fp.x0 : 0u, level.built() ? fp.y1 - fp.y0 : 0u);
  return {header, footprint};
}

}  // namespace

Expected<Image> shade_lit(gpu::Context& ctx, const GBuffer& gbuffer, const CameraBasis& camera, const Image& probe,
                          const ProbeLighting& lighting, const ShadowMaps& maps, const UnshadowedShading& shading) {
  const auto& stacks = lighting.pems.stacks;
  if (stacks.size() != maps.frames.size())
    return make_error(ErrorCode::Internal, "shade_lit needs one shadow map per light");

  std::vector<float> texels;
  std::vector<glm::uvec4> table;
  double t = 0.0;
  for (const PemStack& stack : stacks) {
    PEM_TRY(blend, blend_levels(stack, shading.glossiness));
    t = blend.t;
    for (const PemLevel* level : {blend.lower, blend.upper})
      for (const glm::uvec4& row : pack_level(*level, texels)) table.push_back(row);
  }
  std::vector<glm::vec4> frames;
  for (const ShadowFrame& f : maps.frames) {
    frames.emplace_back(glm::vec3(f.right), float(1.0 / f.half_width));
    frames.emplace_back(glm::vec3(f.up), float(1.0 / f.half_height));
    frames.emplace_back(glm::vec3(f.forward), float(1.0 / f.depth_range));
    frames.emplace_back(glm::vec3(f.origin), 1.0f);
  }

  LitParams params{};
  gpu::store_vec4(params.eye, camera.position, 1.0);
  gpu::store_vec4(params.right, camera.right, camera.tan_half_x);
  gpu::store_vec4(params.up, camera.up, camera.tan_half_y);
  const double r = shading.rotation.value * std::numbers::pi / 180.0;
  params.shading[0] = float(shading.glossiness.value);
  params.shading[1] = float(t);
  params.shading[2] = float(std::cos(r));
  params.shading[3] = float(std::sin(r));
  for (int c = 0; c < 3; ++c) params.background[c] = shading.background_colour[size_t(c)];
  params.background[3] = float(int(shading.background));
  params.size[0] = camera.width;
  params.size[1] = camera.height;
  params.size[2] = probe.width;
  params.size[3] = probe.height;
  params.counts[0] = uint32_t(stacks.size());
  params.counts[1] = maps.size;

  const size_t pixels = size_t(camera.width) * camera.height;
  PEM_TRY(kernel, gpu::ComputeKernel::create(ctx, shade_lit_comp, 9, sizeof(LitParams)));
  PEM_TRY(position, gpu::Buffer::create(ctx, pixels * 16));
  PEM_TRY(normal, gpu::Buffer::create(ctx, pixels * 16));
  PEM_TRY(albedo, gpu::Buffer::create(ctx, pixels * 16));
  PEM_TRY(frame_buffer, gpu::upload_buffer(ctx, std::span<const glm::vec4>(frames)));
  PEM_TRY(pem_texels, gpu::upload_buffer(ctx, std::span<const float>(texels)));
  PEM_TRY(pem_table, gpu::upload_buffer(ctx, std::span<const glm::uvec4>(table)));
  PEM_TRY(probe_texels, gpu::upload_buffer(ctx, std::span<const float>(probe.pixels)));
  PEM_TRY(out, gpu::Buffer::create(ctx, pixels * 16));
  PEM_TRY(arena, gpu::DescriptorArena::create(ctx, 1, 9));
  Status recorded = ok_status();
  PEM_CHECK(ctx.submit_and_wait([&](VkCommandBuffer cmd) {
    gbuffer.targets.colors[0].record_copy_to(cmd, position.handle());
    gbuffer.targets.colors[1].record_copy_to(cmd, normal.handle());
    gbuffer.targets.colors[2].record_copy_to(cmd, albedo.handle());
    const std::array<const gpu::Buffer*, 9> bindings{&position,  &normal,    &albedo,       &maps.depths, &frame_buffer,
                                                      &pem_texels, &pem_table, &probe_texels, &out};
    recorded = kernel.record(cmd, arena, bindings, gpu::push_bytes(params), (camera.width + 7) / 8,
                             (camera.height + 7) / 8);
  }));
  PEM_CHECK(recorded);
  Image image = Image::make(camera.width, camera.height, 4);
  PEM_CHECK(out.download(std::as_writable_bytes(std::span<float>(image.pixels))));
  return image;
}

}  // namespace pem
