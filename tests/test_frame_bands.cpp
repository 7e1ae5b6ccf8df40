// Frames whose per-pixel buffers exceed the device's storage range are shaded in bands of
// rows (lavapipe's 128 MiB ends at 8.4 M pixels): the frames equal one band's, bit for bit.
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "frame/background_pass.hpp"
#include "frame/camera.hpp"
#include "frame/gbuffer_pass.hpp"
#include "frame/gpu_mesh.hpp"
#include "frame/lit_shading_pass.hpp"
#include "frame/shadow_pass.hpp"
#include "gpu_test.hpp"
#include "lighting/probe_lighting.hpp"
#include "test_inputs.hpp"
#include "test_scenes.hpp"

namespace {

using pem::testing::CappedGpuTest;

// 300 x 250 pixels of 16 bytes: 4800 bytes a row, 1.2 MB a buffer; at 1 MiB a band holds
// 216 rows (a whole number of 8-row groups), so the frame takes two bands.
constexpr VkDeviceSize kCappedRange = VkDeviceSize(1) << 20;
constexpr uint32_t kWidth = 300, kHeight = 250;

pem::Scene ground_and_box() {
  pem::Scene s;
  pem::testing::add_quad(s, {-3, 0, 3}, {3, 0, 3}, {3, 0, -3}, {-3, 0, -3}, {0, 1, 0});
  pem::testing::add_quad(s, {-0.5f, 1, 0.5f}, {0.5f, 1, 0.5f}, {0.5f, 1, -0.5f}, {-0.5f, 1, -0.5f}, {0, 1, 0});
  return pem::testing::finish_scene(std::move(s));
}

pem::CameraBasis camera() {
  return *pem::make_camera_basis({{2, 3, 4}, {0, 0.3f, 0}, {0, 1, 0}, 50}, kWidth, kHeight);
}

pem::Image lit_frame(pem::gpu::Context& ctx, pem::SurfaceInputs inputs) {
  auto mesh = pem::upload_mesh(ctx, ground_and_box());
  EXPECT_TRUE(mesh.ok()) << mesh.error().message;
  auto pass = pem::GBufferPass::create(ctx);
  auto gbuffer = pass->render(*mesh, camera(), inputs);
  EXPECT_TRUE(gbuffer.ok()) << gbuffer.error().message;
  const pem::Image probe = pem::testing::smooth_probe(64);
  pem::ProbeLightingParams params;
  params.lights = 4;
  params.pem.base_width = 32;
  auto lighting = pem::build_probe_lighting(ctx, probe, params);
  EXPECT_TRUE(lighting.ok()) << lighting.error().message;
  std::vector<glm::dvec3> toward;
  for (const auto& l : lighting->lights.lights) toward.push_back(l.direction);
  auto maps = pem::render_shadow_maps(ctx, *mesh, toward, 128, inputs);
  EXPECT_TRUE(maps.ok()) << maps.error().message;
  pem::ShadingOptions shading;
  shading.inputs = inputs;
  shading.glossiness = pem::Glossiness{0.5};
  auto frame = pem::shade_lit(ctx, *gbuffer, camera(), probe, *lighting, *maps, shading);
  EXPECT_TRUE(frame.ok()) << frame.error().message;
  return frame.ok() ? std::move(*frame) : pem::Image{};
}

class FrameBandsTest : public CappedGpuTest {
 protected:
  static void SetUpTestSuite() { open_capped(kCappedRange); }
};

TEST_F(FrameBandsTest, ALitFramePastTheStorageRangeIsShadedInBandsEqualToTheWholeFrame) {
  for (const pem::SurfaceInputs inputs : {pem::SurfaceInputs::BaseColour, pem::SurfaceInputs::MetallicRoughness}) {
    const pem::Image whole = lit_frame(gpu(), inputs), banded = lit_frame(capped(), inputs);
    ASSERT_EQ(whole.pixels.size(), size_t(kWidth) * kHeight * 4);
    // Both bands hold covered pixels: the ground fills the lower rows, the sky the upper.
    size_t covered_top = 0, covered_bottom = 0;
    for (uint32_t y = 0; y < kHeight; ++y)
      for (uint32_t x = 0; x < kWidth; ++x) (y < 216 ? covered_top : covered_bottom) += whole.at(x, y)[3] > 0.0f;
    EXPECT_GT(covered_top, 0u);
    EXPECT_GT(covered_bottom, 0u);
    EXPECT_EQ(banded.pixels, whole.pixels) << "inputs " << int(inputs);
  }
}

TEST_F(FrameBandsTest, ABackgroundPastTheStorageRangeIsDrawnInBandsEqualToTheWholeFrame) {
  const pem::Image probe = pem::testing::smooth_probe(64);
  auto whole = pem::render_background(gpu(), probe, pem::Degrees{30.0}, camera());
  auto banded = pem::render_background(capped(), probe, pem::Degrees{30.0}, camera());
  ASSERT_TRUE(whole.ok()) << whole.error().message;
  ASSERT_TRUE(banded.ok()) << banded.error().message;
  EXPECT_EQ(banded->pixels, whole->pixels);
}

}  // namespace
