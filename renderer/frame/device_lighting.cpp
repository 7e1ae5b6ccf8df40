#include "frame/device_lighting.hpp"

#include <span>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "frame/pem_level_entry.hpp"
#include "pem/pem_levels.hpp"

namespace pem {
namespace {

// The mean of a level's row: lookups past the row's centres blend toward it at the pole,
// as pem_level_sample does.
glm::vec3 row_mean(const PemLevel& level, uint32_t row) {
  glm::dvec3 sum(0.0);
  for (uint32_t x = 0; x < level.width; ++x) sum += level.texel(x, row);
  return glm::vec3(sum / double(level.width));
}

// Appends a level's sparse texels; returns its entry of the table (the mirror level keeps
// the plain bilinear lookup at the poles, as pem_level_sample does).
PemLevelEntry pack_level(const PemLevel& level, std::vector<float>& texels) {
  PemLevelEntry e{};
  e.texel_offset = uint32_t(texels.size());
  e.width = level.width;
  e.height = level.height;
  e.pole_blend = level.glossiness < 1.0 ? 1u : 0u;
  texels.insert(texels.end(), level.rgb.begin(), level.rgb.end());
  const TexelRect& fp = level.footprint;
  e.footprint_x0 = fp.x0;
  e.footprint_y0 = fp.y0;
  e.footprint_width = fp.x1 - fp.x0;
  e.footprint_height = fp.y1 - fp.y0;
  e.top_mean = row_mean(level, 0);
  e.bottom_mean = row_mean(level, level.height - 1);
  return e;
}

}  // namespace

size_t DeviceLighting::bytes() const {
  size_t n = size_t(pem_texels.size() + pem_table.size() + variances.size());
  for (const gpu::Buffer& b : probe.buffers) n += size_t(b.size());
  return n;
}

Expected<DeviceLighting> upload_lighting(gpu::Context& ctx, const Image& probe, const ProbeLighting& lighting,
                                         double min_glossiness, double max_glossiness) {
  const auto& stacks = lighting.pems.stacks;
  // Every stack has the same built levels (one set of build parameters); the shader blends
  // between them per pixel, so it gets all of those the glossiness range needs and their
  // blend variances.
  std::vector<float> variance;
  std::vector<size_t> built;
  if (!stacks.empty()) {
    PEM_TRY(layout, pem_layout(lighting.pems.params.base_width));
    const std::vector<bool> needed = pem_needed_levels(layout, min_glossiness, max_glossiness);
    for (size_t k = 0; k < stacks[0].levels.size(); ++k)
      if (stacks[0].levels[k].built() && k < needed.size() && needed[k]) {
        built.push_back(k);
        variance.push_back(float(pem_blend_variance(stacks[0].levels[k].glossiness, stacks[0].levels[k].height)));
      }
  }
  if (!stacks.empty() && built.empty()) return make_error(ErrorCode::Internal, "the PEM stacks have no built level");
  if (variance.empty()) variance.push_back(0.0f);
  std::vector<float> texels;
  std::vector<PemLevelEntry> table;
  for (const PemStack& stack : stacks)
    for (size_t k : built) {
      if (k >= stack.levels.size() || !stack.levels[k].built())
        return make_error(ErrorCode::Internal, "the PEM stacks differ in their built levels");
      table.push_back(pack_level(stack.levels[k], texels));
    }
  // Vulkan buffers cannot be empty: without lights they hold one unused entry.
  if (texels.empty()) texels.push_back(0.0f);
  if (table.empty()) table.push_back(PemLevelEntry{});

  DeviceLighting d;
  d.lights = uint32_t(stacks.size());
  d.built_levels = uint32_t(built.size());
  PEM_TRY(pem_texels, gpu::upload_buffer(ctx, std::span<const float>(texels)));
  PEM_TRY(pem_table, gpu::upload_buffer(ctx, std::span<const PemLevelEntry>(table)));
  PEM_TRY(variances, gpu::upload_buffer(ctx, std::span<const float>(variance)));
  PEM_TRY(probe_texels, gpu::upload_probe(ctx, probe));
  d.pem_texels = std::move(pem_texels);
  d.pem_table = std::move(pem_table);
  d.variances = std::move(variances);
  d.probe = std::move(probe_texels);
  return d;
}

}  // namespace pem
