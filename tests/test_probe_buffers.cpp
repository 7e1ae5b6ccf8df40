// A probe larger than one storage buffer is split into whole rows over up to four; every
// pass that reads it gives the same result as with the probe in one buffer. A context with
// a capped storage range splits a small probe the way a large one is split on lavapipe.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "frame/background_pass.hpp"
#include "frame/camera.hpp"
#include "gpu/probe_buffers.hpp"
#include "gpu_test.hpp"
#include "pem/pem_build.hpp"
#include "probe/median_cut.hpp"
#include "test_inputs.hpp"

namespace {

double largest_difference(const pem::PemSet& a, const pem::PemSet& b) {
  double worst = 0.0;
  EXPECT_EQ(a.stacks.size(), b.stacks.size());
  for (size_t i = 0; i < a.stacks.size(); ++i)
    for (size_t k = 0; k < a.stacks[i].levels.size(); ++k) {
      const auto& la = a.stacks[i].levels[k];
      const auto& lb = b.stacks[i].levels[k];
      EXPECT_EQ(la.rgb.size(), lb.rgb.size());
      for (size_t t = 0; t < std::min(la.rgb.size(), lb.rgb.size()); ++t)
        worst = std::max(worst, std::abs(double(la.rgb[t]) - lb.rgb[t]) / std::max(1e-6, std::abs(double(lb.rgb[t]))));
    }
  return worst;
}

// 512 x 256 RGB float is 6144 bytes a row: 65 rows per buffer, four buffers (the last 61).
constexpr VkDeviceSize kCappedRange = 400000;
constexpr uint32_t kRows = 65;

class SplitProbeTest : public pem::testing::CappedGpuTest {
 protected:
  static void SetUpTestSuite() { open_capped(kCappedRange); }

  // The largest relative difference between the stacks built from the split probe and from
  // the probe in one buffer.
  double split_against_whole(pem::PemFilter filter) {
    const pem::Image p = probe();
    auto lights = pem::median_cut(p, {8, pem::SplitMethod::MedianEnergy});
    EXPECT_TRUE(lights.ok());
    pem::PemBuildParams params;
    params.base_width = 64;
    params.filter = filter;
    auto whole = pem::build_pem_set_gpu(gpu(), p, lights->lights, params);
    auto split = pem::build_pem_set_gpu(capped(), p, lights->lights, params);
    EXPECT_TRUE(whole.ok()) << whole.error().message;
    EXPECT_TRUE(split.ok()) << split.error().message;
    return whole.ok() && split.ok() ? largest_difference(*split, *whole) : 1.0;
  }

  // A smooth probe with a bright texel on each side of the first split, so kernels read
  // across it.
  static pem::Image probe() {
    pem::Image p = pem::testing::smooth_probe(512);
    for (int c = 0; c < 3; ++c) {
      p.at(80, kRows - 1)[c] = 5000.0f;
      p.at(400, kRows)[c] = 3000.0f;
    }
    return p;
  }
};

TEST_F(SplitProbeTest, AProbeOverTheStorageRangeIsSplitIntoWholeRows) {
  const pem::Image p = probe();
  auto buffers = pem::gpu::upload_probe(capped(), p);
  ASSERT_TRUE(buffers.ok()) << buffers.error().message;
  EXPECT_EQ(buffers->rows_per_buffer, kRows);
  for (uint32_t b = 0; b < pem::gpu::kProbeBufferCount; ++b) {
    const uint32_t rows = std::min(kRows, p.height - b * kRows);
    EXPECT_EQ(buffers->buffers[b].size(), VkDeviceSize(rows) * 512 * 3 * sizeof(float));
    auto texels = buffers->buffers[b].download_as<float>(size_t(rows) * 512 * 3);
    ASSERT_TRUE(texels.ok());
    for (uint32_t y = 0; y < rows; ++y)
      for (uint32_t x = 0; x < 512; ++x)
        for (uint32_t c = 0; c < 3; ++c)
          ASSERT_EQ((*texels)[(size_t(y) * 512 + x) * 3 + c], p.at(x, b * kRows + y)[c]) << b << " " << x << "," << y;
  }
}

TEST_F(SplitProbeTest, AProbeFourBuffersCannotHoldIsRefusedNamingItsSize) {
  auto buffers = pem::gpu::upload_probe(capped(), pem::testing::smooth_probe(1024));
  ASSERT_FALSE(buffers.ok());
  EXPECT_EQ(buffers.error().code, pem::ErrorCode::LimitExceeded);
  EXPECT_NE(buffers.error().message.find("1024 x 512"), std::string::npos) << buffers.error().message;
}

TEST_F(SplitProbeTest, AnRgbaProbeIsUploadedAsItsRgb) {
  pem::Image rgba = pem::Image::make(16, 8, 4);
  for (size_t i = 0; i < rgba.pixels.size(); ++i) rgba.pixels[i] = float(i);
  auto buffers = pem::gpu::upload_probe(gpu(), rgba);
  ASSERT_TRUE(buffers.ok()) << buffers.error().message;
  auto texels = buffers->buffers[0].download_as<float>(16 * 8 * 3);
  ASSERT_TRUE(texels.ok());
  for (size_t t = 0; t < 16 * 8; ++t)
    for (size_t c = 0; c < 3; ++c) ASSERT_EQ((*texels)[t * 3 + c], rgba.pixels[t * 4 + c]);
}

TEST_F(SplitProbeTest, FastStacksAreTheSameFromASplitProbe) {
  EXPECT_LE(split_against_whole(pem::PemFilter::Fast), 1e-6);
}

TEST_F(SplitProbeTest, ExactStacksAreTheSameFromASplitProbe) {
  EXPECT_LE(split_against_whole(pem::PemFilter::Exact), 1e-6);
}

TEST_F(SplitProbeTest, TheBackgroundIsTheSameFromASplitProbe) {
  const pem::Image p = probe();
  // Looking up and down crosses every split.
  auto basis = pem::make_camera_basis({{0, 0, 0}, {0.1, 1, 0}, {0, 0, 1}, 170}, 64, 64);
  ASSERT_TRUE(basis.ok());
  auto whole = pem::render_background(gpu(), p, pem::Degrees{30}, *basis);
  auto split = pem::render_background(capped(), p, pem::Degrees{30}, *basis);
  ASSERT_TRUE(whole.ok()) << whole.error().message;
  ASSERT_TRUE(split.ok()) << split.error().message;
  EXPECT_EQ(split->pixels, whole->pixels);
}

}  // namespace
