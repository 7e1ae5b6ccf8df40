#include "pem/pem_build.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <deque>
#include <memory>
#include <span>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "gpu/buffer.hpp"
#include "gpu/compute_kernel.hpp"
#include "gpu/probe_buffers.hpp"
#include "pem/pem_build_plan.hpp"
#include "pem/pem_params.hpp"
#include "probe/equirect.hpp"
#include "shaders/pem_downsample.comp.h"
#include "shaders/pem_exact.comp.h"
#include "shaders/pem_filter.comp.h"
#include "shaders/pem_level0.comp.h"
#include "shaders/pem_level0_moments.comp.h"
#include "shaders/pem_moments_total.comp.h"

namespace pem {
namespace {

constexpr uint32_t kGroupSize = 64;
constexpr uint32_t kMaxGroupsPerDispatch = 65535;
// Exact filter: inner-loop iterations (estimated) per submission, so that no submission
// runs for long on a slow device (lavapipe: about 1e8 per second on 2 cores, a few seconds each;
// a busy machine must not push one past the submission timeout).
constexpr double kExactEvaluationsPerSubmit = 4e8;
// Exact filter: loop iterations one invocation may run per dispatch. llvmpipe ends every
// loop of an invocation, silently, once they have run 65535 iterations in all.
constexpr uint32_t kExactIterationsPerBand = 30000;
// The most storage buffers a kernel binds (the exact kernel: four for its source, six more).
constexpr uint32_t kMaxBindings = 10;
// A source held in one buffer: every float index falls in the first.
constexpr uint32_t kOneBuffer = 0xFFFFFFFFu;
// Fast Lambert moments: level-0 texels per workgroup of partial sums (16 per invocation).
constexpr uint32_t kMomentTexelsPerGroup = 16 * kGroupSize;

// One dispatch over all stacks: its jobs, the group -> job table, and the buffers for them.
struct Pass {
  std::vector<PemJob> jobs;
  std::vector<uint32_t> group_job;
  std::vector<double> group_cost;  // estimated inner-loop work per group (exact passes)
  gpu::Buffer job_buffer, group_buffer, norm_buffer, moment_buffer, partial_buffer;

  void add(PemJob job, double cost_per_texel = 0.0, uint32_t texels_per_group = kGroupSize) {
    job.group_start = uint32_t(group_job.size());
    const uint32_t texels = job.out_w * job.out_h;
    const uint32_t groups = (texels + texels_per_group - 1) / texels_per_group;
    const auto index = uint32_t(jobs.size());
    jobs.push_back(job);
    for (uint32_t g = 0; g < groups; ++g) {
      group_job.push_back(index);
      group_cost.push_back(cost_per_texel * kGroupSize);
    }
  }
  uint32_t groups() const { return uint32_t(group_job.size()); }
  // Exact passes: the row bands of job j, and the most of any job.
  uint32_t bands(size_t j) const { return (jobs[j].in_h + jobs[j].in_band_rows - 1) / jobs[j].in_band_rows; }
  uint32_t max_bands() const {
    uint32_t m = 1;
    for (size_t j = 0; j < jobs.size(); ++j) m = std::max(m, bands(j));
    return m;
  }
  Status upload(gpu::Context& ctx) {
    if (jobs.empty()) return ok_status();
    PEM_TRY(jb, gpu::Buffer::create(ctx, jobs.size() * sizeof(PemJob)));
    PEM_TRY(gb, gpu::Buffer::create(ctx, group_job.size() * sizeof(uint32_t)));
    PEM_CHECK(jb.upload(std::span<const PemJob>(jobs)));
    PEM_CHECK(gb.upload(std::span<const uint32_t>(group_job)));
    job_buffer = std::move(jb);
    group_buffer = std::move(gb);
    return ok_status();
  }
};

PemJob make_job(const Placed& out, uint32_t in_offset, const TexelRect& in, uint32_t in_stride) {
  PemJob j{};
  j.out_offset = out.offset;
  j.out_x0 = out.fp.x0, j.out_y0 = out.fp.y0, j.out_w = out.fp.width(), j.out_h = out.fp.height();
  j.in_offset = in_offset;
  j.in_x0 = in.x0, j.in_y0 = in.y0, j.in_w = in.width(), j.in_h = in.height();
  j.in_stride = in_stride;
  j.in_band_rows = std::max<uint32_t>(1, kExactIterationsPerBand / (in.width() + 4));
  return j;
}

// Float tables of a source grid for the exact kernel.
std::vector<float> source_table(uint32_t width, uint32_t height) {
  std::vector<float> t;
  t.reserve(3 * size_t(height) + 2 * size_t(width));
  for (uint32_t y = 0; y < height; ++y) t.push_back(float(std::cos(row_theta(y, height))));
  for (uint32_t y = 0; y < height; ++y) t.push_back(float(std::sin(row_theta(y, height))));
  for (uint32_t y = 0; y < height; ++y) t.push_back(float(texel_solid_angle(y, width, height)));
  for (uint32_t x = 0; x < width; ++x) t.push_back(float(std::cos(column_phi(x, width))));
  for (uint32_t x = 0; x < width; ++x) t.push_back(float(std::sin(column_phi(x, width))));
  return t;
}

// Filter tables of one fast level, appended to the shared int / float tables.
struct TableRef {
  uint32_t row_base = 0, shift_base = 0, offset_base = 0, frac_base = 0, pre_base = 0, post_base = 0;
};
TableRef append_tables(const PemFastTables& t, std::vector<int32_t>& itab, std::vector<float>& ftab) {
  TableRef ref;
  ref.row_base = uint32_t(itab.size());
  for (uint32_t v : t.tap_row) itab.push_back(int32_t(v));
  ref.shift_base = uint32_t(itab.size());
  for (uint32_t v : t.tap_shift) itab.push_back(int32_t(v));
  ref.offset_base = uint32_t(itab.size());
  itab.insert(itab.end(), t.tap_offset.begin(), t.tap_offset.end());
  ref.frac_base = uint32_t(ftab.size());
  for (double v : t.tap_frac) ftab.push_back(float(v));
  ref.pre_base = uint32_t(ftab.size());
  for (double v : t.pre) ftab.push_back(float(v));
  ref.post_base = uint32_t(ftab.size());
  for (double v : t.post) ftab.push_back(float(v));
  return ref;
}

// Estimated inner-loop iterations of the exact kernel for one output texel: the region's
// texels, or those of a cap of the lobe's reach (twice its area: the walk is per row).
double exact_cost_per_texel(const TexelRect& src, uint32_t src_w, uint32_t src_h, double reach) {
  const double cap = std::min(1.0, (1.0 - std::cos(reach)) / 2.0 * 2.0) * double(src_w) * src_h;
  return std::min(double(src.texels()), cap);
}

// The bounding cap of a Lambert level's closed form (lambert_moments) over a w x h grid:
// its centre and the least r.centre at which the whole rectangle lies within the lobe's
// reach of r, 2 when never. It depends on the rectangle alone, and texel directions are
// separable (q = (sin t cos p, cos t, sin t sin p)), so rows and columns are summed apart.
PemLambertMoments lambert_cap(const TexelRect& rect, uint32_t w, uint32_t h, double reach) {
  double sin_t = 0.0, cos_t = 0.0, cos_p = 0.0, sin_p = 0.0;
  for (uint32_t y = rect.y0; y < rect.y1; ++y) {
    sin_t += std::sin(row_theta(y, h));
    cos_t += std::cos(row_theta(y, h));
  }
  const auto phi = [&](uint32_t x) { return column_phi(x % w, w); };
  for (uint32_t x = rect.x0; x < rect.x1; ++x) {
    cos_p += std::cos(phi(x));
    sin_p += std::sin(phi(x));
  }
  glm::dvec3 centre(sin_t * cos_p, double(rect.width()) * cos_t, sin_t * sin_p);
  PemLambertMoments out{};
  out.cap_min_dot = 2.0f;
  const double length = std::sqrt(glm::dot(centre, centre));
  if (!(length > 1e-9 * double(rect.texels()))) return out;
  centre /= length;
  // centre.q = centre.y cos t + sin t (centre.x cos p + centre.z sin p), with sin t >= 0: the
  // least over the texels takes the least over the columns in every row.
  double least_p = 1.0, least = 1.0;
  for (uint32_t x = rect.x0; x < rect.x1; ++x)
    least_p = std::min(least_p, centre.x * std::cos(phi(x)) + centre.z * std::sin(phi(x)));
  for (uint32_t y = rect.y0; y < rect.y1; ++y)
    least = std::min(least, centre.y * std::cos(row_theta(y, h)) + std::sin(row_theta(y, h)) * least_p);
  // A margin well above the float rounding of the kernel's directions.
  const double allowed = reach - std::acos(std::clamp(least, -1.0, 1.0)) - 1e-4;
  if (allowed > 0.0) {
    out.cap_centre = glm::vec3(centre);
    out.cap_min_dot = float(std::cos(allowed));
  }
  return out;
}

// A Lambert level's closed form for one source (see pem_exact.comp): where the whole
// rectangle lies within the lobe's reach of r, sum L omega (r.q - eps) = r.M - eps E. Returns
// the cap (lambert_cap), M per channel and E, in double. `texel(x, y)`: the source's radiance.
template <class Texel>
PemLambertMoments lambert_moments(const TexelRect& rect, uint32_t w, uint32_t h, double reach, Texel texel) {
  glm::dvec3 e(0.0), m[3] = {glm::dvec3(0.0), glm::dvec3(0.0), glm::dvec3(0.0)};
  for (uint32_t y = rect.y0; y < rect.y1; ++y) {
    const double omega = texel_solid_angle(y, w, h), theta = row_theta(y, h);
    for (uint32_t x = rect.x0; x < rect.x1; ++x) {
      const double phi = column_phi(x % w, w);
      const glm::dvec3 q(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
      const glm::dvec3 radiance = texel(x, y);
      e += radiance * omega;
      for (int c = 0; c < 3; ++c) m[c] += radiance[c] * omega * q;
    }
  }
  PemLambertMoments out = lambert_cap(rect, w, h, reach);
  out.moment_r = glm::vec3(m[0]);
  out.moment_g = glm::vec3(m[1]);
  out.moment_b = glm::vec3(m[2]);
  out.energy = glm::vec3(e);
  return out;
}

template <class T>
Expected<gpu::Buffer> make_buffer(gpu::Context& ctx, const std::vector<T>& data, size_t& total) {
  const size_t bytes = std::max<size_t>(data.size() * sizeof(T), 16);
  PEM_TRY(b, gpu::Buffer::create(ctx, bytes));
  if (!data.empty()) PEM_CHECK(b.upload(std::span<const T>(data)));
  total += bytes;
  return b;
}

Expected<gpu::Buffer> make_storage(gpu::Context& ctx, uint64_t floats, size_t& total) {
  const size_t bytes = std::max<size_t>(size_t(floats) * sizeof(float), 16);
  total += bytes;
  return gpu::Buffer::create(ctx, bytes);
}

// A recorded dispatch: which kernel, bindings, push constants, group range.
struct Dispatch {
  const gpu::ComputeKernel* kernel = nullptr;
  std::vector<const gpu::Buffer*> buffers;
  std::vector<std::byte> push;
  uint32_t group_base = 0, groups = 0;
  size_t push_group_base_offset = 0;  // where group_base sits in `push`
};

template <class P>
Dispatch make_dispatch(const gpu::ComputeKernel& kernel, std::vector<const gpu::Buffer*> buffers, const P& push,
                       size_t group_base_offset) {
  Dispatch d;
  d.kernel = &kernel;
  d.buffers = std::move(buffers);
  const auto bytes = gpu::push_bytes(push);
  d.push.assign(bytes.begin(), bytes.end());
  d.push_group_base_offset = group_base_offset;
  return d;
}

// Splits a pass's groups into dispatches of at most kMaxGroupsPerDispatch groups, and
// starts a new submission whenever the estimated cost would pass `budget`.
void schedule(const Dispatch& proto, const std::vector<double>& group_cost, double budget,
              std::vector<std::vector<Dispatch>>& submits, double& pending_cost, uint64_t& evaluations) {
  const auto groups = uint32_t(group_cost.size());
  uint32_t g = 0;
  while (g < groups) {
    uint32_t end = g;
    double cost = 0.0;
    while (end < groups && end - g < kMaxGroupsPerDispatch) {
      const double c = group_cost[end];
      if (end > g && budget > 0.0 && pending_cost + cost + c > budget) break;
      cost += c;
      ++end;
    }
    if (budget > 0.0 && pending_cost > 0.0 && pending_cost + cost > budget) {
      submits.emplace_back();
      pending_cost = 0.0;
    }
    Dispatch d = proto;
    d.group_base = g;
    d.groups = end - g;
    std::memcpy(d.push.data() + d.push_group_base_offset, &d.group_base, sizeof(uint32_t));
    submits.back().push_back(std::move(d));
    pending_cost += cost;
    evaluations += uint64_t(cost);
    g = end;
  }
}

// The device side of a build: the source, the buffers the plan places footprints in, the
// fast filter's tables and the kernels.
struct PemBuildResources {
  gpu::ProbeBuffers probe;
  gpu::Buffer placeholder, levels, pre, down;
  gpu::Buffer itab, ftab, probe_tab, base_tab;
  std::vector<TableRef> table_refs;  // fast: per pyramid level, into itab / ftab
  TableRef prefilter_ref;
  std::shared_ptr<const gpu::ComputeKernel> level0, downsample, filter, exact, moments_partial, moments_total;
  size_t device_bytes = 0;
};

Expected<PemBuildResources> allocate_build(gpu::Context& ctx, const Image& probe, const PemBuildPlan& plan) {
  PemBuildResources r;
  PEM_TRY(probe_buffers, gpu::upload_probe(ctx, probe));
  r.probe = std::move(probe_buffers);
  for (const gpu::Buffer& b : r.probe.buffers) r.device_bytes += size_t(b.size());
  PEM_TRY(placeholder, make_storage(ctx, 0, r.device_bytes));
  PEM_TRY(levels, make_storage(ctx, plan.levels_floats, r.device_bytes));
  PEM_TRY(pre, make_storage(ctx, plan.pre_floats, r.device_bytes));
  PEM_TRY(down, make_storage(ctx, plan.down_floats, r.device_bytes));
  r.placeholder = std::move(placeholder);
  r.levels = std::move(levels);
  r.pre = std::move(pre);
  r.down = std::move(down);

  std::vector<int32_t> itab;
  std::vector<float> ftab;
  r.table_refs.resize(plan.layout.levels.size());
  if (plan.fast) {
    r.prefilter_ref = append_tables(plan.prefilter_tables, itab, ftab);
    for (size_t k = 1; k <= plan.deepest_pyramid; ++k) r.table_refs[k] = append_tables(plan.tables[k], itab, ftab);
  }
  PEM_TRY(itab_buffer, make_buffer(ctx, itab, r.device_bytes));
  PEM_TRY(ftab_buffer, make_buffer(ctx, ftab, r.device_bytes));
  PEM_TRY(probe_tab, make_buffer(ctx, plan.fast ? std::vector<float>{} : source_table(probe.width, probe.height),
                                 r.device_bytes));
  PEM_TRY(base_tab, make_buffer(ctx, plan.fast ? source_table(plan.base_w, plan.base_h) : std::vector<float>{},
                                r.device_bytes));
  r.itab = std::move(itab_buffer);
  r.ftab = std::move(ftab_buffer);
  r.probe_tab = std::move(probe_tab);
  r.base_tab = std::move(base_tab);

  PEM_TRY(level0, ctx.kernel(pem_level0_comp, 7, sizeof(PemLevel0Params)));
  PEM_TRY(downsample, ctx.kernel(pem_downsample_comp, 4, sizeof(PemDownsampleParams)));
  PEM_TRY(filter, ctx.kernel(pem_filter_comp, 6, sizeof(PemFilterParams)));
  PEM_TRY(exact, ctx.kernel(pem_exact_comp, kMaxBindings, sizeof(PemExactParams)));
  PEM_TRY(moments_partial, ctx.kernel(pem_level0_moments_comp, 5, sizeof(PemMomentsParams)));
  PEM_TRY(moments_total, ctx.kernel(pem_moments_total_comp, 3, sizeof(PemMomentsParams)));
  r.level0 = std::move(level0);
  r.downsample = std::move(downsample);
  r.filter = std::move(filter);
  r.exact = std::move(exact);
  r.moments_partial = std::move(moments_partial);
  r.moments_total = std::move(moments_total);
  return r;
}

// The recorded work: the passes, in order, and the dispatches of each submission.
struct PemRecording {
  std::deque<Pass> passes;  // stable addresses: dispatches point at their buffers
  std::vector<std::vector<Dispatch>> submits = std::vector<std::vector<Dispatch>>(1);
  double pending = 0.0;  // estimated cost of the last submission so far
  uint64_t evaluations = 0;
};

// What the exact kernel reads: four buffers, each holding `floats_per_buffer` floats of a
// `width` x `height` grid, and that grid's direction table.
struct ExactSource {
  std::array<const gpu::Buffer*, gpu::kProbeBufferCount> buffers{};
  const gpu::Buffer* table = nullptr;
  uint32_t width = 0, height = 0, floats_per_buffer = 0;
};

Status record_level0(gpu::Context& ctx, const Image& probe, const std::vector<Light>& lights,
                     const PemBuildPlan& plan, PemBuildResources& res, PemRecording& rec) {
  Pass& pass = rec.passes.emplace_back();
  for (size_t i = 0; i < lights.size(); ++i) pass.add(make_job(plan.placed[i][0], 0, lights[i].rect, 0));
  PEM_CHECK(pass.upload(ctx));
  const PemLevel0Params push{probe.width, probe.height, res.probe.floats_per_buffer(), plan.factor, plan.base_w, 0};
  const auto probe_bindings = res.probe.bindings();
  schedule(make_dispatch(*res.level0,
                         {probe_bindings[0], probe_bindings[1], probe_bindings[2], probe_bindings[3], &res.levels,
                          &pass.job_buffer, &pass.group_buffer},
                         push, offsetof(PemLevel0Params, group_base)),
           pass.group_cost, 0.0, rec.submits, rec.pending, rec.evaluations);
  return ok_status();
}

Status record_filter(gpu::Context& ctx, Pass& pass, const gpu::Buffer& in, const gpu::Buffer& out,
                     const PemFastTables& t, const TableRef& ref, PemBuildResources& res, PemRecording& rec) {
  PEM_CHECK(pass.upload(ctx));
  const PemFilterParams push{t.width,       t.height,     ref.row_base,  ref.shift_base, ref.offset_base,
                             ref.frac_base, ref.pre_base, ref.post_base, 0};
  schedule(make_dispatch(*res.filter, {&in, &out, &pass.job_buffer, &pass.group_buffer, &res.itab, &res.ftab}, push,
                         offsetof(PemFilterParams, group_base)),
           pass.group_cost, 0.0, rec.submits, rec.pending, rec.evaluations);
  return ok_status();
}

Status record_downsample(gpu::Context& ctx, Pass& pass, const gpu::Buffer& in, const PemLevelSpec& above,
                         PemBuildResources& res, PemRecording& rec) {
  PEM_CHECK(pass.upload(ctx));
  const PemDownsampleParams push{above.width, above.height, 0};
  schedule(make_dispatch(*res.downsample, {&in, &res.down, &pass.job_buffer, &pass.group_buffer}, push,
                         offsetof(PemDownsampleParams, group_base)),
           pass.group_cost, 0.0, rec.submits, rec.pending, rec.evaluations);
  return ok_status();
}

// One dispatch per band of rows; a group's cost is its job's share for that band.
// `moments`: a Lambert pass's moments per job, for the closed form; null: none.
Status record_exact(gpu::Context& ctx, Pass& pass, const ExactSource& src, const PemLevelSpec& spec, double exponent,
                    const gpu::Buffer* moments, PemBuildResources& res, PemRecording& rec) {
  PEM_CHECK(pass.upload(ctx));
  const PemLobe lobe = pem_lobe(exponent);
  std::vector<float> norms;
  for (double z : pem_exact_row_norms(lobe, src.width, src.height, spec.width, spec.height)) norms.push_back(float(z));
  PEM_TRY(norm_buffer, make_buffer(ctx, norms, res.device_bytes));
  pass.norm_buffer = std::move(norm_buffer);
  for (uint32_t band = 0; band < pass.max_bands(); ++band) {
    const PemExactParams push{src.width,           src.height,         src.floats_per_buffer,
                              spec.width,          spec.height,        0,
                              float(lobe.exponent), float(lobe.epsilon), float(lobe.cos_reach),
                              float(lobe.reach),   band,               moments ? 1u : 0u};
    std::vector<double> cost(pass.groups());
    for (uint32_t g = 0; g < pass.groups(); ++g) {
      const uint32_t bands = pass.bands(pass.group_job[g]);
      cost[g] = band < bands ? pass.group_cost[g] / bands : 0.0;
    }
    schedule(make_dispatch(*res.exact,
                           {src.buffers[0], src.buffers[1], src.buffers[2], src.buffers[3], &res.levels,
                            &pass.job_buffer, &pass.group_buffer, src.table, &pass.norm_buffer,
                            moments ? moments : &res.placeholder},
                           push, offsetof(PemExactParams, group_base)),
             cost, kExactEvaluationsPerSubmit, rec.submits, rec.pending, rec.evaluations);
  }
  return ok_status();
}

// Fast pyramid level k: filtered from the level above, its prefiltered copy, or the
// downsampled copy of either.
Status record_pyramid_level(gpu::Context& ctx, const PemBuildPlan& plan, size_t k, PemBuildResources& res,
                            PemRecording& rec) {
  const size_t n_stacks = plan.placed.size();
  const PemLevelSpec& spec = plan.layout.levels[k];
  const gpu::Buffer* in_buffer = &res.levels;
  std::vector<Placed> in_placed(n_stacks);
  for (size_t i = 0; i < n_stacks; ++i) in_placed[i] = plan.placed[i][k - 1];
  if (spec.prefilter) {
    Pass& pass = rec.passes.emplace_back();
    for (size_t i = 0; i < n_stacks; ++i)
      pass.add(make_job(plan.pre_placed[i], in_placed[i].offset, in_placed[i].fp, 0));
    PEM_CHECK(record_filter(ctx, pass, res.levels, res.pre, plan.prefilter_tables, res.prefilter_ref, res, rec));
    in_buffer = &res.pre;
    in_placed = plan.pre_placed;
  }
  if (spec.downsample) {
    Pass& pass = rec.passes.emplace_back();
    for (size_t i = 0; i < n_stacks; ++i)
      pass.add(make_job(plan.down_placed[k][i], in_placed[i].offset, in_placed[i].fp, 0));
    PEM_CHECK(record_downsample(ctx, pass, *in_buffer, plan.layout.levels[k - 1], res, rec));
    in_buffer = &res.down;
    in_placed = plan.down_placed[k];
  }
  Pass& pass = rec.passes.emplace_back();
  for (size_t i = 0; i < n_stacks; ++i) pass.add(make_job(plan.placed[i][k], in_placed[i].offset, in_placed[i].fp, 0));
  return record_filter(ctx, pass, *in_buffer, res.levels, plan.tables[k], res.table_refs[k], res, rec);
}

// The Lambert moments of every stack's level 0 into `moments` (its caps already there), on
// the device: partial sums per group of texels, then one group per stack adds its partials.
Status record_level0_moments(gpu::Context& ctx, const PemBuildPlan& plan, const gpu::Buffer& moments,
                             PemBuildResources& res, PemRecording& rec) {
  Pass& pass = rec.passes.emplace_back();
  for (const std::vector<Placed>& stack : plan.placed)
    pass.add(make_job(stack[0], stack[0].offset, stack[0].fp, 0), 0.0, kMomentTexelsPerGroup);
  PEM_CHECK(pass.upload(ctx));
  PEM_TRY(partials, make_storage(ctx, uint64_t(pass.groups()) * 12, res.device_bytes));
  pass.partial_buffer = std::move(partials);
  const PemMomentsParams push{plan.base_w, plan.base_h, kMomentTexelsPerGroup, 0};
  schedule(make_dispatch(*res.moments_partial,
                         {&res.levels, &pass.job_buffer, &pass.group_buffer, &res.base_tab, &pass.partial_buffer}, push,
                         offsetof(PemMomentsParams, group_base)),
           pass.group_cost, 0.0, rec.submits, rec.pending, rec.evaluations);
  schedule(make_dispatch(*res.moments_total, {&pass.job_buffer, &pass.partial_buffer, &moments}, push,
                         offsetof(PemMomentsParams, group_base)),
           std::vector<double>(pass.jobs.size(), 0.0), 0.0, rec.submits, rec.pending, rec.evaluations);
  return ok_status();
}

// The fast Lambert level: the exact lobe over each stack's level 0, with its closed form.
// The caps come from the regions' rectangles; the moments from the level 0s on the device.
Status record_fast_lambert(gpu::Context& ctx, const std::vector<Light>& lights, const PemBuildPlan& plan,
                           PemBuildResources& res, PemRecording& rec) {
  const double reach = pem_lobe(1.0).reach;
  Pass& pass = rec.passes.emplace_back();
  std::vector<PemLambertMoments> caps;
  for (size_t i = 0; i < lights.size(); ++i) {
    const Placed& src = plan.placed[i][0];
    pass.add(make_job(plan.placed[i][plan.lambert], src.offset, src.fp, src.fp.width()),
             exact_cost_per_texel(src.fp, plan.base_w, plan.base_h, reach));
    caps.push_back(lambert_cap(src.fp, plan.base_w, plan.base_h, reach));
  }
  PEM_TRY(moment_buffer, make_buffer(ctx, caps, res.device_bytes));
  pass.moment_buffer = std::move(moment_buffer);
  PEM_CHECK(record_level0_moments(ctx, plan, pass.moment_buffer, res, rec));
  const ExactSource src{{&res.levels, &res.placeholder, &res.placeholder, &res.placeholder},
                        &res.base_tab,
                        plan.base_w,
                        plan.base_h,
                        kOneBuffer};
  return record_exact(ctx, pass, src, plan.layout.levels[plan.lambert], 1.0, &pass.moment_buffer, res, rec);
}

// Exact level k of every stack, straight from the probe.
Status record_exact_level(gpu::Context& ctx, const Image& probe, const std::vector<Light>& lights,
                          const PemBuildPlan& plan, size_t k, PemBuildResources& res, PemRecording& rec) {
  const PemLevelSpec& spec = plan.layout.levels[k];
  const double reach = pem_lobe(spec.exponent).reach;
  const bool lambert = k == plan.lambert;
  Pass& pass = rec.passes.emplace_back();
  std::vector<PemLambertMoments> moments;  // the Lambert level's, from the probe's texels
  for (size_t i = 0; i < lights.size(); ++i) {
    const TexelRect& r = lights[i].rect;
    pass.add(make_job(plan.placed[i][k], (r.y0 * probe.width + r.x0) * 3, r, probe.width),
             exact_cost_per_texel(r, probe.width, probe.height, reach));
    if (lambert)
      moments.push_back(lambert_moments(r, probe.width, probe.height, reach,
                                        [&](uint32_t x, uint32_t y) { return glm::dvec3(probe.rgb(x, y)); }));
  }
  if (lambert) {
    PEM_TRY(moment_buffer, make_buffer(ctx, moments, res.device_bytes));
    pass.moment_buffer = std::move(moment_buffer);
  }
  const ExactSource src{res.probe.bindings(), &res.probe_tab, probe.width, probe.height,
                        res.probe.floats_per_buffer()};
  return record_exact(ctx, pass, src, spec, spec.exponent, lambert ? &pass.moment_buffer : nullptr, res, rec);
}

Expected<PemRecording> record_build(gpu::Context& ctx, const Image& probe, const std::vector<Light>& lights,
                                    const PemBuildPlan& plan, PemBuildResources& res) {
  PemRecording rec;
  PEM_CHECK(record_level0(ctx, probe, lights, plan, res, rec));
  if (plan.fast) {
    for (size_t k = 1; k <= plan.deepest_pyramid; ++k) PEM_CHECK(record_pyramid_level(ctx, plan, k, res, rec));
    if (plan.computed[plan.lambert]) PEM_CHECK(record_fast_lambert(ctx, lights, plan, res, rec));
  } else {
    for (size_t k = 1; k < plan.layout.levels.size(); ++k)
      if (plan.computed[k]) PEM_CHECK(record_exact_level(ctx, probe, lights, plan, k, res, rec));
  }
  return rec;
}

// Runs the submissions in order; returns how many there were.
Expected<uint32_t> submit_build(gpu::Context& ctx, const std::vector<std::vector<Dispatch>>& submits) {
  uint32_t submissions = 0;
  for (const auto& batch : submits) {
    if (batch.empty()) continue;
    PEM_TRY(arena, gpu::DescriptorArena::create(ctx, uint32_t(batch.size()), uint32_t(batch.size()) * kMaxBindings));
    Status recorded = ok_status();
    PEM_CHECK(ctx.submit_and_wait([&](VkCommandBuffer cmd) {
      for (const Dispatch& d : batch) {
        if (!recorded.ok()) return;
        recorded = d.kernel->record(cmd, arena, d.buffers, d.push, d.groups);
      }
    }));
    PEM_CHECK(recorded);
    ++submissions;
  }
  return submissions;
}

// The levels that were asked for, copied out of the levels buffer.
Expected<PemSet> read_back(const PemBuildPlan& plan, const gpu::Buffer& levels) {
  PEM_TRY(all, levels.download_as<float>(size_t(plan.levels_floats)));
  const size_t n_levels = plan.layout.levels.size();
  PemSet set;
  set.params = plan.params;
  set.stacks.resize(plan.placed.size());
  for (size_t i = 0; i < set.stacks.size(); ++i) {
    PemStack& stack = set.stacks[i];
    stack.levels.resize(n_levels);
    for (size_t k = 0; k < n_levels; ++k) {
      PemLevel& level = stack.levels[k];
      const PemLevelSpec& spec = plan.layout.levels[k];
      level.width = spec.width;
      level.height = spec.height;
      level.glossiness = spec.glossiness;
      const Placed& placed = plan.placed[i][k];
      if (!plan.needed[k] || !placed.valid) continue;
      level.footprint = placed.fp;
      const auto first = all.begin() + placed.offset;
      level.rgb.assign(first, first + ptrdiff_t(level.footprint.texels() * 3));
    }
  }
  return set;
}

}  // namespace

Expected<PemSet> build_pem_set_gpu(gpu::Context& ctx, const Image& probe, const std::vector<Light>& lights,
                                   const PemBuildParams& requested, PemBuildStats* stats) {
  const auto t_start = std::chrono::steady_clock::now();
  PEM_CHECK(validate_pem_inputs(probe, lights, requested));
  PEM_TRY(plan, plan_pem_build(probe, lights, requested));
  PEM_TRY(res, allocate_build(ctx, probe, plan));
  PEM_TRY(rec, record_build(ctx, probe, lights, plan, res));
  const auto t_gpu = std::chrono::steady_clock::now();
  PEM_TRY(submissions, submit_build(ctx, rec.submits));
  const double gpu_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_gpu).count();
  PEM_TRY(set, read_back(plan, res.levels));
  if (stats) {
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    stats->gpu_seconds = gpu_seconds;
    stats->lobe_evaluations = rec.evaluations;
    stats->submissions = submissions;
    stats->device_bytes = res.device_bytes;
  }
  return set;
}

}  // namespace pem
