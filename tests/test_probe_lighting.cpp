#include <filesystem>
#include <random>

#include <unistd.h>

#include <gtest/gtest.h>

#include "gpu_test.hpp"
#include "lighting/probe_lighting.hpp"

namespace {

using pem::testing::GpuTest;

pem::Image sky_with_sun() {
  auto probe = pem::Image::make(64, 32, 3);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> sky(0.2f, 1.0f);
  for (float& v : probe.pixels) v = sky(rng);
  probe.at(40, 9)[0] = probe.at(40, 9)[1] = probe.at(40, 9)[2] = 5e4f;
  return probe;
}

pem::ProbeLightingParams small_params() {
  pem::ProbeLightingParams p;
  p.lights = 4;
  p.pem.base_width = 32;
  return p;
}

std::filesystem::path fresh_dir(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("pem_lighting_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

void expect_same(const pem::ProbeLighting& a, const pem::ProbeLighting& b) {
  ASSERT_EQ(a.lights.lights.size(), b.lights.lights.size());
  for (size_t i = 0; i < a.lights.lights.size(); ++i) {
    EXPECT_EQ(a.lights.lights[i].direction, b.lights.lights[i].direction);
    EXPECT_EQ(a.lights.lights[i].rect, b.lights.lights[i].rect);
  }
  ASSERT_EQ(a.pems.stacks.size(), b.pems.stacks.size());
  for (size_t i = 0; i < a.pems.stacks.size(); ++i) {
    ASSERT_EQ(a.pems.stacks[i].levels.size(), b.pems.stacks[i].levels.size());
    for (size_t k = 0; k < a.pems.stacks[i].levels.size(); ++k)
      EXPECT_EQ(a.pems.stacks[i].levels[k].rgb, b.pems.stacks[i].levels[k].rgb);
  }
}

TEST_F(GpuTest, LightingEncodingRoundTripsExactly) {
  auto built = pem::build_probe_lighting(gpu(), sky_with_sun(), small_params());
  ASSERT_TRUE(built.ok()) << built.error().message;
  auto decoded = pem::decode_lighting(pem::encode_lighting(*built));
  ASSERT_TRUE(decoded.ok()) << decoded.error().message;
  expect_same(*built, **decoded);
}

TEST_F(GpuTest, TruncatedLightingEncodingIsAnErrorAtEveryLength) {
  auto built = pem::build_probe_lighting(gpu(), sky_with_sun(), small_params());
  ASSERT_TRUE(built.ok());
  const auto bytes = pem::encode_lighting(*built);
  for (size_t n = 0; n < bytes.size(); n += 1 + n / 16)
    ASSERT_FALSE(pem::decode_lighting(std::span(bytes).first(n)).ok()) << "length " << n;
}

TEST_F(GpuTest, LightingCacheBuildsOnceAndThenHits) {
  auto cache = pem::LightingCache::create(size_t(64) << 20, std::nullopt);
  ASSERT_TRUE(cache.ok());
  const auto probe = sky_with_sun();
  auto first = (*cache)->get(gpu(), probe, small_params());
  auto second = (*cache)->get(gpu(), probe, small_params());
  ASSERT_TRUE(first.ok() && second.ok());
  EXPECT_EQ(first->get(), second->get());
  EXPECT_EQ((*cache)->stats().builds, 1u);
  EXPECT_EQ((*cache)->stats().hits, 1u);
}

TEST_F(GpuTest, LightingCacheKeyFollowsTheParameters) {
  auto cache = pem::LightingCache::create(size_t(64) << 20, std::nullopt);
  ASSERT_TRUE(cache.ok());
  const auto probe = sky_with_sun();
  auto params = small_params();
  ASSERT_TRUE((*cache)->get(gpu(), probe, params).ok());
  params.lights = 8;
  ASSERT_TRUE((*cache)->get(gpu(), probe, params).ok());
  EXPECT_EQ((*cache)->stats().builds, 2u);
}

TEST_F(GpuTest, LightingCacheReloadsFromDiskWithoutRebuilding) {
  const auto dir = fresh_dir("disk");
  const auto probe = sky_with_sun();
  std::shared_ptr<const pem::ProbeLighting> original;
  {
    auto cache = pem::LightingCache::create(size_t(64) << 20, dir);
    ASSERT_TRUE(cache.ok()) << cache.error().message;
    auto got = (*cache)->get(gpu(), probe, small_params());
    ASSERT_TRUE(got.ok());
    original = *got;
    EXPECT_EQ((*cache)->stats().disk_writes, 1u);
  }
  auto cache = pem::LightingCache::create(size_t(64) << 20, dir);
  ASSERT_TRUE(cache.ok());
  auto reloaded = (*cache)->get(gpu(), probe, small_params());
  ASSERT_TRUE(reloaded.ok());
  EXPECT_EQ((*cache)->stats().builds, 0u);
  EXPECT_EQ((*cache)->stats().disk_hits, 1u);
  expect_same(*original, **reloaded);
  std::filesystem::remove_all(dir);
}

TEST(ProbeLighting, PixelHashChangesWithOneTexel) {
  auto probe = sky_with_sun();
  const auto before = pem::hash_probe_pixels(probe);
  probe.at(3, 3)[1] += 1e-3f;
  EXPECT_FALSE(before == pem::hash_probe_pixels(probe));
}

}  // namespace
