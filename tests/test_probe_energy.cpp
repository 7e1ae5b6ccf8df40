#include <filesystem>
#include <random>

#include <gtest/gtest.h>

#include "gpu_test.hpp"
#include "image/image_io.hpp"
#include "probe/probe_energy.hpp"
#include "shared_assets.hpp"

namespace {

using pem::testing::GpuTest;

pem::Image random_probe(uint32_t height, uint32_t seed) {
  std::mt19937 rng(seed);
  std::lognormal_distribution<float> radiance(0.0f, 2.0f);
  auto probe = pem::Image::make(2 * height, height, 3);
  for (float& v : probe.pixels) v = radiance(rng);
  return probe;
}

void expect_relative_near(const pem::RadiantEnergy& gpu, const pem::RadiantEnergy& cpu, double tolerance) {
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(gpu[c], cpu[c], tolerance * std::abs(cpu[c])) << "channel " << c;
}

TEST_F(GpuTest, ProbeEnergyOnTheGpuMatchesTheDoubleCpuSumOnRandomProbes) {
  uint32_t seed = 1;
  for (uint32_t height : {1u, 3u, 64u, 257u, 1024u}) {
    const auto probe = random_probe(height, seed++);
    auto energy = pem::probe_energy_gpu(gpu(), probe);
    ASSERT_TRUE(energy.ok()) << energy.error().message;
    expect_relative_near(*energy, pem::probe_energy_cpu(probe), 1e-5);
  }
}

TEST_F(GpuTest, ProbeEnergyOfAConstantProbeIsFourPiTimesTheRadiance) {
  const auto probe = pem::Image::make(512, 256, 3, 2.0f);
  auto energy = pem::probe_energy_gpu(gpu(), probe);
  ASSERT_TRUE(energy.ok());
  // The midpoint rule over sin(theta) is within 1e-4 of 4 pi at 256 rows.
  for (int c = 0; c < 3; ++c) EXPECT_NEAR((*energy)[c], 2.0 * 4.0 * 3.14159265358979, 1e-3);
}

TEST_F(GpuTest, ProbeEnergyOnTheGpuMatchesTheCpuOnTheSharedProbes) {
  PEM_REQUIRE_SHARED();
  for (const auto& entry : std::filesystem::directory_iterator(pem::testing::shared_dir() / "assets/probes")) {
    const auto ext = entry.path().extension();
    if (ext != ".hdr" && ext != ".exr") continue;
    auto probe = pem::read_probe(entry.path());
    ASSERT_TRUE(probe.ok()) << probe.error().message;
    auto energy = pem::probe_energy_gpu(gpu(), probe->image);
    ASSERT_TRUE(energy.ok()) << energy.error().message;
    SCOPED_TRACE(entry.path().filename().string());
    expect_relative_near(*energy, pem::probe_energy_cpu(probe->image), 1e-5);
  }
}

}  // namespace
