#include "frame/lit_shading_pass.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "gpu/buffer.hpp"
#include "gpu/compute_kernel.hpp"
#include "gpu/probe_buffers.hpp"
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
  uint32_t batch[4];
};

// The mean of a level's row as float bits: lookups past the row's centres blend toward it
// at the pole, as pem_level_sample does.
glm::uvec4 row_mean_bits(const PemLevel& level, uint32_t row) {
  glm::dvec3 sum(0.0);
  for (uint32_t x = 0; x < level.width; ++x) sum += level.texel(x, row);
  const glm::vec3 mean(sum / double(level.width));
  return {std::bit_cast<uint32_t>(mean.x), std::bit_cast<uint32_t>(mean.y), std::bit_cast<uint32_t>(mean.z), 0u};
}

// Appends a level's sparse texels; returns its rows of the table: (offset, width, height),
// footprint, and the means of its top and bottom rows (w = 1: blend toward them at the
// poles; the mirror level keeps the plain bilinear lookup, as pem_level_sample does).
std::array<glm::uvec4, 4> pack_level(const PemLevel& level, std::vector<float>& texels) {
  const glm::uvec4 header(uint32_t(texels.size()), level.width, level.height, 0u);
  texels.insert(texels.end(), level.rgb.begin(), level.rgb.end());
  const TexelRect& fp = level.footprint;
  const glm::uvec4 footprint(fp.x0, fp.y0, fp.x1 - fp.x0, fp.y1 - fp.y0);
  const uint32_t pole_blend = level.glossiness < 1.0 ? 1u : 0u;
  glm::uvec4 top = row_mean_bits(level, 0), bottom = row_mean_bits(level, level.height - 1);
  top.w = bottom.w = pole_blend;
  return {header, footprint, top, bottom};
}

// The shadow filter's taps of a 2D Gaussian of unit variance per axis (golden-angle spiral,
// radii at the Rayleigh quantiles; shade_lit.comp's kShadowTaps and kOuterTap); the filter's
// are the search's turned by 1.3 rad.
constexpr uint32_t kShadowTaps = 12;
constexpr double kFilterTurn = 1.3;

glm::dvec2 gaussian_tap(uint32_t i, double turn) {
  const double r = std::sqrt(-2.0 * std::log(1.0 - (i + 0.5) / kShadowTaps));
  const double a = i * 2.39996323 + turn;
  return r * glm::dvec2(std::cos(a), std::sin(a));
}

// The direction each filter tap of a light stands for: the same for every pixel, so
// computed once here rather than per pixel and light.
void append_tap_directions(const ShadowFrame& f, double spread, std::vector<glm::vec4>& frames) {
  const double sigma = spread * 0.70710678;  // per axis
  for (uint32_t i = 0; i < kShadowTaps; ++i) {
    const glm::dvec2 t = gaussian_tap(i, kFilterTurn);
    const glm::dvec3 d = -f.forward + std::tan(std::clamp(sigma * t.x, -1.4, 1.4)) * f.right +
                         std::tan(std::clamp(sigma * t.y, -1.4, 1.4)) * f.up;
    frames.emplace_back(glm::vec3(glm::normalize(d)), 0.0f);
  }
}

}  // namespace

Expected<Image> shade_lit(gpu::Context& ctx, const GBuffer& gbuffer, const CameraBasis& camera, const Image& probe,
                          const ProbeLighting& lighting, const ShadowMaps& maps, const ShadingOptions& shading,
                          const std::vector<float>* traced_visibility) {
  const auto& stacks = lighting.pems.stacks;
  const size_t pixels = size_t(camera.width) * camera.height;
  if (traced_visibility) {
    if (!maps.frames.empty())
      return make_error(ErrorCode::Internal, "shade_lit takes traced visibility or shadow maps, not both");
    if (traced_visibility->size() != pixels * stacks.size())
      return make_error(ErrorCode::Internal, "shade_lit's traced visibility holds " +
                                                 std::to_string(traced_visibility->size()) +
                                                 " values, not pixels x lights = " + std::to_string(pixels * stacks.size()));
    // One storage buffer holds it all (the maps are split into several; this buffer is not).
    if (traced_visibility->size() * sizeof(float) > ctx.info().max_storage_buffer_range)
      return make_error(ErrorCode::LimitExceeded, "traced visibility of " + std::to_string(pixels) + " pixels x " +
                                                      std::to_string(stacks.size()) +
                                                      " lights exceeds the device's storage-buffer range");
  } else if (stacks.size() != maps.frames.size()) {
    return make_error(ErrorCode::Internal, "shade_lit needs one shadow map per light");
  }

  // Every stack has the same built levels (one set of build parameters); the shader blends
  // between them per pixel, so it gets all of them and their blend variances.
  std::vector<float> variance;
  std::vector<size_t> built;
  if (!stacks.empty())
    for (size_t k = 0; k < stacks[0].levels.size(); ++k)
      if (stacks[0].levels[k].built()) {
        built.push_back(k);
        variance.push_back(float(pem_blend_variance(stacks[0].levels[k].glossiness, stacks[0].levels[k].height)));
      }
  if (!stacks.empty() && built.empty()) return make_error(ErrorCode::Internal, "the PEM stacks have no built level");
  if (variance.empty()) variance.push_back(0.0f);
  std::vector<float> texels;
  std::vector<glm::uvec4> table;
  for (const PemStack& stack : stacks)
    for (size_t k : built) {
      if (k >= stack.levels.size() || !stack.levels[k].built())
        return make_error(ErrorCode::Internal, "the PEM stacks differ in their built levels");
      for (const glm::uvec4& row : pack_level(stack.levels[k], texels)) table.push_back(row);
    }
  if (texels.empty()) texels.push_back(0.0f);
  if (table.empty()) table.emplace_back(0u);
  std::vector<glm::vec4> frames;
  for (uint32_t i = 0; i < kShadowTaps; ++i)
    frames.emplace_back(glm::vec2(gaussian_tap(i, 0.0)), glm::vec2(gaussian_tap(i, kFilterTurn)));
  for (size_t i = 0; i < maps.frames.size(); ++i) {
    const ShadowFrame& f = maps.frames[i];
    frames.emplace_back(glm::vec3(f.right), float(1.0 / f.half_width));
    frames.emplace_back(glm::vec3(f.up), float(1.0 / f.half_height));
    frames.emplace_back(glm::vec3(f.forward), float(1.0 / f.depth_range));
    frames.emplace_back(glm::vec3(f.origin), 1.0f);
    const double spread = i < maps.spread.size() ? maps.spread[i] : 0.0;
    frames.emplace_back(float(spread), 0.0f, 0.0f, 0.0f);
    append_tap_directions(f, spread, frames);
  }

  LitParams params{};
  gpu::store_vec4(params.eye, camera.position, 1.0);
  gpu::store_vec4(params.right, camera.right, camera.tan_half_x);
  gpu::store_vec4(params.up, camera.up, camera.tan_half_y);
  const double r = shading.rotation.value * std::numbers::pi / 180.0;
  params.shading[0] = float(shading.glossiness.value);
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
  params.counts[2] = uint32_t(built.size());
  params.counts[3] = shading.inputs == SurfaceInputs::MetallicRoughness ? 0u : 1u;

  constexpr uint32_t kBindings = 13 + gpu::kProbeBufferCount;
  PEM_TRY(kernel, ctx.kernel(shade_lit_comp, kBindings, sizeof(LitParams)));
  std::array<gpu::Buffer, 6> targets;
  for (gpu::Buffer& target : targets) {
    PEM_TRY(buffer, gpu::Buffer::create(ctx, pixels * 16));
    target = std::move(buffer);
  }
  PEM_TRY(frame_buffer, gpu::upload_buffer(ctx, std::span<const glm::vec4>(frames)));
  PEM_TRY(pem_texels, gpu::upload_buffer(ctx, std::span<const float>(texels)));
  PEM_TRY(pem_table, gpu::upload_buffer(ctx, std::span<const glm::uvec4>(table)));
  PEM_TRY(variances, gpu::upload_buffer(ctx, std::span<const float>(variance)));
  PEM_TRY(probe_texels, gpu::upload_probe(ctx, probe));
  params.shading[1] = std::bit_cast<float>(probe_texels.floats_per_buffer());
  PEM_TRY(out, gpu::Buffer::create(ctx, pixels * 16));
  const std::vector<float> no_traced(1, 1.0f);
  const bool traced_given = traced_visibility && !traced_visibility->empty();
  PEM_TRY(traced, gpu::upload_buffer(ctx, std::span<const float>(traced_given ? *traced_visibility : no_traced)));
  // A frame without lights (the mirror) still binds a depth buffer.
  gpu::Buffer no_maps;
  if (maps.depths.empty()) {
    PEM_TRY(placeholder, gpu::Buffer::create(ctx, 16));
    no_maps = std::move(placeholder);
  }
  // One dispatch per buffer of shadow maps; each after the first adds its lights' terms.
  // Traced visibility needs no maps: one dispatch takes every light.
  const uint32_t batches = std::max<uint32_t>(uint32_t(maps.depths.size()), 1);
  const uint32_t per_batch = traced_visibility ? std::max<uint32_t>(params.counts[0], 1) : maps.maps_per_buffer;
  PEM_TRY(arena, gpu::DescriptorArena::create(ctx, batches, kBindings));
  Status recorded = ok_status();
  PEM_CHECK(ctx.submit_and_wait([&](VkCommandBuffer cmd) {
    for (size_t t = 0; t < targets.size(); ++t) gbuffer.targets.colors[t].record_copy_to(cmd, targets[t].handle());
    for (uint32_t b = 0; b < batches && recorded.ok(); ++b) {
      const gpu::Buffer& depths = maps.depths.empty() ? no_maps : maps.depths[b];
      LitParams batch = params;
      batch.batch[0] = b * per_batch;
      batch.batch[1] = std::min(params.counts[0] - std::min(params.counts[0], batch.batch[0]), per_batch);
      batch.batch[2] = b > 0 ? 1u : 0u;
      batch.batch[3] = traced_visibility ? 1u : 0u;
      const auto probe_bindings = probe_texels.bindings();
      const std::array<const gpu::Buffer*, kBindings> bindings{
          &targets[0],       &targets[1],       &targets[2],       &targets[3], &targets[4], &targets[5],
          &depths,           &frame_buffer,     &pem_texels,       &pem_table,  &variances,  &out,
          probe_bindings[0], probe_bindings[1], probe_bindings[2], probe_bindings[3], &traced};
      recorded = kernel->record(cmd, arena, bindings, gpu::push_bytes(batch), (camera.width + 7) / 8,
                               (camera.height + 7) / 8);
    }
  }));
  PEM_CHECK(recorded);
  Image image = Image::make(camera.width, camera.height, 4);
  PEM_CHECK(out.download(std::as_writable_bytes(std::span<float>(image.pixels))));
  return image;
}

}  // namespace pem
