#include "pem/pem_build_plan.hpp"

#include <algorithm>
#include <string>

namespace pem {
namespace {

// Level 0 loops over factor^2 probe texels per invocation: kept far below llvmpipe's limit
// of 65535 loop iterations per invocation.
constexpr uint32_t kMaxLevel0Factor = 128;

void place(Placed& p, const TexelRect& fp, uint64_t& cursor) {
  p.fp = fp;
  p.offset = uint32_t(cursor);
  p.valid = true;
  cursor += fp.texels() * 3;
}

// Exact computes the needed levels; fast runs the pyramid down to the deepest needed
// pyramid level. Level 0 always (it is the fast chain's and the fast Lambert's source).
void choose_levels(PemBuildPlan& plan) {
  const size_t n_levels = plan.layout.levels.size();
  for (size_t k = 1; k < plan.lambert; ++k)
    if (plan.needed[k]) plan.deepest_pyramid = k;
  plan.computed.assign(n_levels, false);
  plan.computed[0] = true;
  for (size_t k = 1; k < n_levels; ++k)
    plan.computed[k] = plan.fast ? (k <= plan.deepest_pyramid || (k == plan.lambert && plan.needed[k])) : plan.needed[k];
}

// The fast chain of one stack: level 0, then each pyramid level from the one above
// (through its prefiltered copy where the level asks for one), then the Lambert level from level 0.
void place_fast_stack(PemBuildPlan& plan, size_t i, const TexelRect& fp0) {
  const PemLayout& layout = plan.layout;
  TexelRect prev = fp0;
  for (size_t k = 1; k <= plan.deepest_pyramid; ++k) {
    const PemLevelSpec& spec = layout.levels[k];
    TexelRect in = prev;
    if (spec.prefilter) {
      in = pem_filter_footprint(plan.prefilter_tables, in);
      place(plan.pre_placed[i], in, plan.pre_floats);
    }
    if (spec.downsample) in = pem_downsample_footprint(in, layout.levels[k - 1].width);
    prev = pem_filter_footprint(plan.tables[k], in);
    place(plan.placed[i][k], prev, plan.levels_floats);
  }
  if (plan.computed[plan.lambert]) {
    const PemLevelSpec& spec = layout.levels[plan.lambert];
    place(plan.placed[i][plan.lambert],
          pem_exact_footprint(fp0, plan.base_w, plan.base_h, pem_lobe(1.0).reach, spec.width, spec.height),
          plan.levels_floats);
  }
}

// The exact filter reads every level straight from the probe.
void place_exact_stack(PemBuildPlan& plan, size_t i, const Image& probe, const TexelRect& region) {
  for (size_t k = 1; k < plan.layout.levels.size(); ++k) {
    if (!plan.computed[k]) continue;
    const PemLevelSpec& spec = plan.layout.levels[k];
    place(plan.placed[i][k],
          pem_exact_footprint(region, probe.width, probe.height, pem_lobe(spec.exponent).reach, spec.width,
                              spec.height),
          plan.levels_floats);
  }
}

// The downsampled inputs, one level at a time, share one buffer.
void place_downsampled(PemBuildPlan& plan) {
  const size_t n_stacks = plan.placed.size();
  for (size_t k = 1; k <= plan.deepest_pyramid; ++k) {
    if (!plan.layout.levels[k].downsample) continue;
    uint64_t cursor = 0;
    for (size_t i = 0; i < n_stacks; ++i) {
      const TexelRect in = plan.layout.levels[k].prefilter ? plan.pre_placed[i].fp : plan.placed[i][k - 1].fp;
      place(plan.down_placed[k][i], pem_downsample_footprint(in, plan.layout.levels[k - 1].width), cursor);
    }
    plan.down_floats = std::max(plan.down_floats, cursor);
  }
}

}  // namespace

Expected<PemBuildPlan> plan_pem_build(const Image& probe, const std::vector<Light>& lights,
                                      const PemBuildParams& requested) {
  PemBuildPlan plan;
  plan.params = pem_effective_params(probe, requested);
  PEM_TRY(layout, pem_layout(plan.params.base_width));
  plan.layout = std::move(layout);
  plan.needed = pem_needed_levels(plan.layout, plan.params.min_glossiness, plan.params.max_glossiness);
  const size_t n_levels = plan.layout.levels.size();
  plan.lambert = n_levels - 1;
  plan.factor = probe.width / plan.params.base_width;
  if (plan.factor > kMaxLevel0Factor)
    return make_error(ErrorCode::Unsupported, "PEM level 0 would box " + std::to_string(plan.factor) + " x " +
                                                  std::to_string(plan.factor) + " probe texels per texel (at most " +
                                                  std::to_string(kMaxLevel0Factor) + "); use a larger base width");
  plan.base_w = plan.params.base_width;
  plan.base_h = plan.base_w / 2;
  plan.fast = plan.params.filter == PemFilter::Fast;
  choose_levels(plan);

  plan.tables.resize(n_levels);
  if (plan.fast)
    for (size_t k = 1; k <= plan.deepest_pyramid; ++k) plan.tables[k] = pem_fast_tables(plan.layout.levels[k]);
  plan.prefilter_tables = pem_fast_tables(pem_prefilter_spec(plan.base_w));

  const size_t n_stacks = lights.size();
  plan.placed.assign(n_stacks, std::vector<Placed>(n_levels));
  plan.pre_placed.assign(n_stacks, Placed{});
  plan.down_placed.assign(n_levels, std::vector<Placed>(n_stacks));
  for (size_t i = 0; i < n_stacks; ++i) {
    const TexelRect fp0 = pem_level0_footprint(lights[i].rect, plan.factor);
    place(plan.placed[i][0], fp0, plan.levels_floats);
    if (plan.fast)
      place_fast_stack(plan, i, fp0);
    else
      place_exact_stack(plan, i, probe, lights[i].rect);
  }
  if (plan.fast) place_downsampled(plan);
  return plan;
}

}  // namespace pem
