// Whole frames of the reference tracer with the glTF BRDF against its other paths: the
// smooth white metal is the `mirror` override, and the overrides never read the model.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "frame/camera.hpp"
#include "reference_tracer.hpp"
#include "test_inputs.hpp"
#include "test_scenes.hpp"

namespace {

// A unit sphere resting on a ground square of half-size 4: the sphere's lower half
// reflects the ground (occluded: 0 in both paths) and the ground reflects the sphere.
pem::Scene sphere_on_ground(const pem::Material& material) {
  pem::Scene s;
  pem::testing::add_quad(s, {-4, 0, 4}, {4, 0, 4}, {4, 0, -4}, {-4, 0, -4}, {0, 1, 0});
  pem::testing::add_sphere(s, {0, 1, 0}, 1.0f);
  s = pem::testing::finish_scene(std::move(s));
  s.materials[0] = material;
  return s;
}

pem::ReferenceFrame render(const pem::Scene& scene, pem::ReferenceMaterial material, pem::ReferenceModel model,
                           uint32_t samples) {
  const pem::Camera camera{{2.85, 2.81, 4.07}, {0, 1, 0}, {0, 1, 0}, 40};
  pem::ReferenceShading shading;
  shading.material = material;
  shading.model = model;
  shading.background = pem::Background::Transparent;
  pem::ReferenceOptions options;
  options.samples = samples;
  auto out = pem::render_reference(scene, pem::testing::smooth_probe(256), pem::Degrees{0.0},
                                   *pem::make_camera_basis(camera, 48, 48), shading, options);
  EXPECT_TRUE(out.ok()) << out.error().message;
  return out.ok() ? *out : pem::ReferenceFrame{};
}

TEST(GltfBrdfScene, SmoothWhiteMetalRendersAsTheMirrorOverride) {
  pem::Material smooth_metal;
  smooth_metal.base_color_factor = glm::vec4(1.0f);
  smooth_metal.metallic_factor = 1.0f;
  smooth_metal.roughness_factor = 0.0f;
  const pem::Scene scene = sphere_on_ground(smooth_metal);
  const auto gltf = render(scene, pem::ReferenceMaterial::MetallicRoughness, pem::ReferenceModel::Gltf, 64);
  const auto mirror = render(scene, pem::ReferenceMaterial::Mirror, pem::ReferenceModel::Gltf, 2);
  double squared = 0.0, sum = 0.0;
  size_t values = 0;
  std::vector<double> relative;  // per lit value
  for (uint32_t y = 0; y < 48; ++y)
    for (uint32_t x = 0; x < 48; ++x) {
      ASSERT_EQ(gltf.frame.at(x, y)[3], mirror.frame.at(x, y)[3]);
      if (mirror.frame.at(x, y)[3] == 0.0f) continue;
      for (int c = 0; c < 3; ++c) {
        const double a = gltf.frame.at(x, y)[c], b = mirror.frame.at(x, y)[c];
        squared += (a - b) * (a - b);
        sum += b;
        ++values;
        if (b > 0.0) relative.push_back(std::abs(a - b) / b);
      }
    }
  ASSERT_GT(relative.size(), 1000u);
  std::nth_element(relative.begin(), relative.begin() + relative.size() / 2, relative.end());
  const double median = relative[relative.size() / 2];
  const double rel_rms = std::sqrt(squared / double(values)) / (sum / double(values));
  std::printf("glTF r = 0 metal against the mirror: median %.1e, relRMSE %.2e, its noise estimate %.2e\n", median,
              rel_rms, gltf.noise_rel_rms);
  // Most pixels read the mirror's value to within what a lobe 1e-4 rad wide (α at roughness
  // 0) sees of a smooth probe; the rest is the MIS estimate's noise (environment samples in
  // GGX's long tails), which its two halves measure.
  EXPECT_LT(median, 1e-4);
  EXPECT_LT(gltf.noise_rel_rms, 3e-3);
  EXPECT_LT(rel_rms, 2.0 * gltf.noise_rel_rms + 1e-5);
}

TEST(GltfBrdfScene, OverridesIgnoreTheReferenceModel) {
  pem::Material m;
  m.base_color_factor = glm::vec4(0.8f, 0.5f, 0.3f, 1.0f);
  m.metallic_factor = 0.5f;
  m.roughness_factor = 0.4f;
  const pem::Scene scene = sphere_on_ground(m);
  for (auto material : {pem::ReferenceMaterial::Lambert, pem::ReferenceMaterial::Mirror}) {
    const auto gltf = render(scene, material, pem::ReferenceModel::Gltf, 16);
    const auto pem_model = render(scene, material, pem::ReferenceModel::Pem, 16);
    EXPECT_EQ(gltf.frame.pixels, pem_model.frame.pixels) << int(material);
    EXPECT_EQ(gltf.noise_rel_rms, pem_model.noise_rel_rms) << int(material);
  }
}

}  // namespace
