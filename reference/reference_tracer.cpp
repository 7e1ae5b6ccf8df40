#include "reference_tracer.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "brdf_estimator.hpp"
#include "embree_scene.hpp"
#include "env_sampler.hpp"
#include "lobe_estimator.hpp"
#include "material_response.hpp"
#include "parallel_rows.hpp"
#include "random.hpp"
#include "reference_inputs.hpp"
#include "surface.hpp"

namespace pem {
namespace {

using reference::EmbreeScene;
using reference::EnvironmentSampler;

struct Job {
  const Scene* scene = nullptr;
  const CameraBasis* camera = nullptr;
  const ReferenceShading* shading = nullptr;
  reference::Lighting lighting;
  uint64_t seed = 0;
  uint32_t half_samples = 0;
  SrgbDecode srgb_decode = SrgbDecode::BeforeFiltering;
};

// Per row, so that the totals are summed in a fixed order whatever the threads did.
struct RowNoise {
  double squared_difference = 0.0;  // Σ (a − b)² over covered pixels and RGB
  double sum = 0.0;                 // Σ (a + b)/2
  uint64_t values = 0;
};

glm::dvec3 background(const Job& job, const Direction& d) {
  const ReferenceShading& s = *job.shading;
  if (s.background == Background::Probe) return environment_radiance(*job.lighting.environment, d);
  if (s.background == Background::Colour)
    return {s.background_colour[0], s.background_colour[1], s.background_colour[2]};
  return glm::dvec3(0.0);
}

// One half's estimate of a covered pixel: what the surface emits plus its weighted terms.
glm::dvec3 estimate(const Job& job, const reference::SurfacePoint& point, const reference::SurfaceResponse& response,
                    const Direction& ray, reference::Pcg32& rng) {
  glm::dvec3 value = response.emitted;
  const ReferenceModel model = job.shading->model;
  if (response.has_gltf && (model == ReferenceModel::Gltf || model == ReferenceModel::GltfAveragedDiffuse))
    return value + reference::brdf_integral(job.lighting, point, response.gltf, -ray, job.half_samples, rng);
  for (size_t i = 0; i < response.lobe_count; ++i) {
    const reference::WeightedLobe& lobe = response.lobes[i];
    if (!(lobe.weight.x > 0.0 || lobe.weight.y > 0.0 || lobe.weight.z > 0.0)) continue;
    value += lobe.weight * reference::lobe_integral(job.lighting, point, lobe, job.half_samples, rng);
  }
  return value;
}

void render_row(const Job& job, uint32_t y, Image& frame, RowNoise& noise) {
  const CameraBasis& camera = *job.camera;
  for (uint32_t x = 0; x < camera.width; ++x) {
    float* out = frame.at(x, y);
    const Direction d = camera_ray(camera, x, y);
    const auto hit = job.lighting.geometry->intersect(camera.position, d);
    if (!hit) {
      const glm::dvec3 bg = background(job, d);
      for (int c = 0; c < 3; ++c) out[c] = float(bg[c]);
      out[3] = 0.0f;
      continue;
    }
    const auto point = reference::surface_point(*job.scene, hit->triangle, hit->material, hit->u, hit->v, d);
    const auto response = reference::surface_response(*job.scene, point, d, *job.shading, job.srgb_decode);
    const uint64_t pixel = uint64_t(y) * camera.width + x;
    reference::Pcg32 rng_a(job.seed, pixel, 0), rng_b(job.seed, pixel, 1);
    const glm::dvec3 a = estimate(job, point, response, d, rng_a);
    const glm::dvec3 b = estimate(job, point, response, d, rng_b);
    for (int c = 0; c < 3; ++c) {
      out[c] = float(0.5 * (a[c] + b[c]));
      noise.squared_difference += (a[c] - b[c]) * (a[c] - b[c]);
      noise.sum += 0.5 * (a[c] + b[c]);
    }
    noise.values += 3;
    out[3] = 1.0f;
  }
}

double relative_noise(const std::vector<RowNoise>& rows) {
  RowNoise total;
  for (const RowNoise& r : rows) {
    total.squared_difference += r.squared_difference;
    total.sum += r.sum;
    total.values += r.values;
  }
  if (total.values == 0 || !(total.sum > 0.0)) return 0.0;
  const double n = double(total.values);
  return std::sqrt(total.squared_difference / n) / 2.0 / (total.sum / n);
}

}  // namespace

Expected<ReferenceFrame> render_reference(const Scene& scene, const Image& probe, Degrees rotation,
                                          const CameraBasis& camera, const ReferenceShading& shading,
                                          const ReferenceOptions& options) {
  PEM_CHECK(reference::check_probe(probe));
  PEM_CHECK(reference::check_scene(scene));
  PEM_CHECK(reference::check_settings(camera, shading, options));
  // Alpha is ignored (opaque) under every override and the uniform glossiness.
  const bool cutouts = shading.material == ReferenceMaterial::MetallicRoughness;
  PEM_TRY(geometry, EmbreeScene::build(scene, cutouts));
  const EnvironmentSampler environment = reference::make_environment_sampler(probe, rotation);

  Job job;
  job.scene = &scene;
  job.camera = &camera;
  job.shading = &shading;
  job.lighting = {&geometry, &environment};
  job.seed = options.seed;
  job.half_samples = options.samples / 2 + options.samples % 2;
  job.srgb_decode = options.srgb_decode;

  ReferenceFrame result;
  result.frame = Image::make(camera.width, camera.height, 4);
  result.samples = 2 * job.half_samples;
  std::vector<RowNoise> noise(camera.height);
  reference::for_each_row(camera.height, options.threads,
                          [&](uint32_t y) { render_row(job, y, result.frame, noise[y]); });
  result.noise_rel_rms = relative_noise(noise);
  return result;
}

}  // namespace pem
