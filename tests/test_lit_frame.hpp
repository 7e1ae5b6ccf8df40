#pragma once
// A small frame shaded through shadow maps, set up the way the shadow and visibility tests
// need it: the scene rasterised at 64 x 64 (LitFrameOptions::size), `lights` regions with
// only their Lambert level (base width 64), one 512² map per light, hard shadows unless
// LitFrameOptions::soft gives each map its region's spread.
#include <cstdint>
#include <utility>
#include <vector>

#include <glm/vec3.hpp>
#include <gtest/gtest.h>

#include "frame/camera.hpp"
#include "frame/gbuffer_pass.hpp"
#include "frame/gpu_mesh.hpp"
#include "frame/lit_shading_pass.hpp"
#include "frame/shadow_pass.hpp"
#include "gpu/context.hpp"
#include "image/image.hpp"
#include "lighting/probe_lighting.hpp"
#include "probe/light_spread.hpp"
#include "scene/scene.hpp"

namespace pem::testing {

struct LitFrame {
  GBuffer gbuffer;
  CameraBasis basis;
  ProbeLighting lighting;
  Image frame;
};

struct LitFrameOptions {
  uint32_t size = 64;
  uint32_t map_size = 512;
  bool soft = false;
};

inline LitFrame render_with_shadow_maps(gpu::Context& ctx, const Scene& scene, const Image& probe,
                                        const Camera& camera, uint32_t lights, const LitFrameOptions& options = {}) {
  auto mesh = upload_mesh(ctx, scene);
  EXPECT_TRUE(mesh.ok()) << mesh.error().message;
  auto pass = GBufferPass::create(ctx);
  auto basis = make_camera_basis(camera, options.size, options.size);
  auto gbuffer = pass->render(*mesh, *basis);
  EXPECT_TRUE(gbuffer.ok()) << gbuffer.error().message;
  ProbeLightingParams params;
  params.lights = lights;
  params.pem.base_width = 64;
  params.pem.min_glossiness = params.pem.max_glossiness = 0.0;
  auto lighting = build_probe_lighting(ctx, probe, params);
  EXPECT_TRUE(lighting.ok()) << lighting.error().message;
  std::vector<glm::dvec3> toward;
  for (const auto& l : lighting->lights.lights) toward.push_back(l.direction);
  auto maps = render_shadow_maps(ctx, *mesh, toward, options.map_size);
  EXPECT_TRUE(maps.ok()) << maps.error().message;
  if (options.soft) maps->spread = radiance_weighted_spreads(probe, lighting->lights.lights);
  auto frame = shade_lit(ctx, *gbuffer, *basis, probe, *lighting, *maps, {});
  EXPECT_TRUE(frame.ok()) << frame.error().message;
  return {std::move(*gbuffer), *basis, std::move(*lighting), std::move(*frame)};
}

}  // namespace pem::testing
