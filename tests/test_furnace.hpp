#pragma once
// A lone surface point lit by a probe, for the tests of the glTF BRDF and of the tracer's
// estimator for it (reference/brdf_estimator.hpp): the origin facing +Z, with nothing in its
// upper hemisphere (the only geometry is a small quad far below it).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

#include <glm/common.hpp>
#include <glm/exponential.hpp>
#include <glm/vec3.hpp>

#include "brdf_estimator.hpp"
#include "embree_scene.hpp"
#include "env_sampler.hpp"
#include "gltf_brdf.hpp"
#include "image/image.hpp"
#include "random.hpp"
#include "test_scenes.hpp"

namespace pem::testing {

// The view at n·v = mu in the x-z plane, n = +Z.
inline Direction view_at(double mu) { return {std::sqrt(std::max(0.0, 1.0 - mu * mu)), 0.0, mu}; }

// A white metal (F0 = 1) or, with base colour 0, the Fresnel weight (1 − v·h)⁵ alone.
inline reference::GltfSurface metal(double roughness, double base = 1.0) {
  return reference::GltfSurface{glm::dvec3(base), 1.0, roughness, {0, 0, 1}};
}

// The mean of independent runs and its standard error, per channel.
struct Estimate {
  glm::dvec3 mean{0.0};
  glm::dvec3 standard_error{0.0};
};

// `run(seed)` for seeds 1 … replicates: each run an independent estimate of the same value.
template <class Run>
Estimate replicate(uint32_t replicates, Run&& run) {
  glm::dvec3 sum(0.0), sum2(0.0);
  for (uint32_t k = 1; k <= replicates; ++k) {
    const glm::dvec3 x = run(uint64_t(k));
    sum += x;
    sum2 += x * x;
  }
  const double n = replicates;
  const glm::dvec3 mean = sum / n;
  const glm::dvec3 variance = glm::max(sum2 / n - mean * mean, glm::dvec3(0.0)) * (n / (n - 1.0));
  return {mean, glm::sqrt(variance / n)};
}

struct Furnace {
  Image probe;
  Scene scene;
  reference::EmbreeScene geometry;
  reference::EnvironmentSampler env;
  reference::SurfacePoint point;

  explicit Furnace(Image p)
      : probe(std::move(p)), scene(make_scene()), geometry(std::move(*reference::EmbreeScene::build(scene, false))),
        env(reference::make_environment_sampler(probe, Degrees{0.0})) {
    point.position = glm::dvec3(0.0);
    point.normal = {0, 0, 1};
  }
  Furnace(const Furnace&) = delete;  // env points at this furnace's own probe

  static Scene make_scene() {
    Scene s;
    add_quad(s, {-1, -1, -100}, {1, -1, -100}, {1, 1, -100}, {-1, 1, -100}, {0, 0, 1});
    return finish_scene(s);
  }

  // The tracer's estimate of ∫ L f cos with `samples` directions from each strategy.
  glm::dvec3 integral(const reference::GltfSurface& s, const Direction& v, uint32_t samples,
                      uint64_t seed = 3) const {
    reference::Pcg32 rng(seed, 0, 0);
    return reference::brdf_integral({&geometry, &env}, point, s, v, samples, rng);
  }

  Estimate estimate(const reference::GltfSurface& s, const Direction& v, uint32_t samples,
                    uint32_t replicates) const {
    return replicate(replicates, [&](uint64_t seed) { return integral(s, v, samples, seed); });
  }
};

}  // namespace pem::testing
