#include "frame/gbuffer_pass.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/geometric.hpp>

#include "frame/gbuffer_params.hpp"
#include "shaders/gbuffer.frag.h"
#include "shaders/gbuffer.vert.h"

namespace pem {
namespace {

// The near plane sits a small fraction of the way to the scene's far side: with reversed
// depth this costs no precision, and geometry closer than it is clipped.
double near_distance(const Bounds& bounds, const glm::dvec3& eye) {
  const glm::dvec3 centre = (glm::dvec3(bounds.min) + glm::dvec3(bounds.max)) * 0.5;
  const double reach = glm::length(centre - eye) + 0.5 * glm::length(glm::dvec3(bounds.max) - glm::dvec3(bounds.min));
  return std::max(reach * 1e-6, 1e-30);
}

}  // namespace

Expected<GBufferPass> GBufferPass::create(gpu::Context& ctx) {
  gpu::RasterPipelineDesc desc;
  desc.vertex_spirv = gbuffer_vert;
  desc.fragment_spirv = gbuffer_frag;
  desc.vertex_attributes = {VK_FORMAT_R32G32B32_SFLOAT, VK_FORMAT_R32G32B32_SFLOAT, VK_FORMAT_R32G32B32A32_SFLOAT,
                            VK_FORMAT_R32G32_SFLOAT, VK_FORMAT_R32G32_SFLOAT, VK_FORMAT_R32G32B32A32_SFLOAT};
  desc.color_formats.assign(6, VK_FORMAT_R32G32B32A32_SFLOAT);
  desc.depth_format = VK_FORMAT_D32_SFLOAT;
  desc.push_constant_bytes = sizeof(GBufferParams);
  desc.storage_buffers = kMaterialBufferCount;
  GBufferPass pass;
  pass.ctx_ = &ctx;
  PEM_TRY(pipeline, gpu::RasterPipeline::create(ctx, desc));
  pass.pipeline_ = std::move(pipeline);
  return pass;
}

Expected<GBuffer> GBufferPass::render(const GpuMesh& mesh, const CameraBasis& camera, SurfaceInputs inputs) const {
  GBuffer g;
  PEM_TRY(targets, pipeline_.make_targets(camera.width, camera.height));
  g.targets = std::move(targets);
  GBufferParams base{};
  base.eye = glm::vec3(camera.position);
  base.right = glm::vec3(camera.right);
  base.inv_tan_half_x = float(1.0 / camera.tan_half_x);
  base.up = glm::vec3(camera.up);
  base.inv_tan_half_y = float(1.0 / camera.tan_half_y);
  base.forward = glm::vec3(camera.forward);
  base.near_distance = float(near_distance(mesh.bounds, camera.position));
  std::vector<GBufferParams> params(mesh.primitives.size(), base);
  std::vector<gpu::DrawRange> draws;
  for (size_t i = 0; i < mesh.primitives.size(); ++i) {
    params[i].material = mesh.primitives[i].material;
    params[i].metallic_roughness = inputs == SurfaceInputs::MetallicRoughness ? 1u : 0u;
    draws.push_back({mesh.primitives[i].first_index, mesh.primitives[i].index_count,
                     gpu::push_bytes(params[i])});
  }
  PEM_TRY(arena, gpu::DescriptorArena::create(*ctx_, 1, kMaterialBufferCount));
  const std::array<const gpu::Buffer*, 6> vertex{&mesh.positions, &mesh.normals, &mesh.colors,
                                                 &mesh.uv0,       &mesh.uv1,     &mesh.tangents};
  const auto storage = mesh.material_buffers();
  const float clear[4] = {0, 0, 0, 0};
  Status recorded = ok_status();
  PEM_CHECK(ctx_->submit_and_wait([&](VkCommandBuffer cmd) {
    recorded = pipeline_.record(cmd, arena, g.targets, vertex, mesh.indices, storage, draws, clear, 0.0f);
  }));
  PEM_CHECK(recorded);
  return g;
}

Expected<Image> download_target(const gpu::DeviceImage& image) {
  if (image.format() != VK_FORMAT_R32G32B32A32_SFLOAT)
    return make_error(ErrorCode::Internal, "download_target reads RGBA float images only");
  Image out = Image::make(image.width(), image.height(), 4);
  PEM_CHECK(image.download(std::as_writable_bytes(std::span<float>(out.pixels))));
  return out;
}

}  // namespace pem
