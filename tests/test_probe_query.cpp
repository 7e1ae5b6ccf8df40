#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "gpu_test.hpp"
#include "image/image_io.hpp"
#include "probe_query.hpp"
#include "render_job.hpp"
#include "render_session.hpp"
#include "session_probes.hpp"
#include "test_inputs.hpp"

namespace {

using pem::testing::GpuTest;

std::vector<uint8_t> exr_bytes(const pem::Image& image) {
  pem::EncodeOptions exr;
  exr.format = pem::ImageFormat::Exr;
  auto bytes = pem::encode_image(image, exr);
  EXPECT_TRUE(bytes.ok());
  return bytes.ok() ? *bytes : std::vector<uint8_t>{};
}

// A 64 x 32 probe as a client would send it: EXR bytes.
pem::api::LoadedProbe smooth() {
  auto decoded = pem::read_probe_memory(exr_bytes(pem::testing::smooth_probe(64)), "exr");
  EXPECT_TRUE(decoded.ok());
  auto loaded = pem::api::make_loaded_probe(std::move(decoded).value());
  EXPECT_TRUE(loaded.ok());
  return loaded.ok() ? std::move(loaded).value() : pem::api::LoadedProbe{};
}

TEST(ProbeQuery, SummaryJsonHasTheStatisticsAndTheLights) {
  const auto probe = smooth();
  const auto summary = pem::api::probe_summary(probe, {4, pem::SplitMethod::MedianEnergy});
  ASSERT_TRUE(summary.ok()) << summary.error().message;
  const auto json = pem::api::probe_summary_json(*summary, "smooth.exr");
  EXPECT_EQ(json["file"], "smooth.exr");
  EXPECT_EQ(json["width"], 64);
  EXPECT_EQ(json["height"], 32);
  EXPECT_EQ(json["lights"].size(), 4u);
  EXPECT_EQ(json["lights_requested"], 4);
  EXPECT_EQ(json["energy"].size(), 3u);
}

TEST(ProbeQuery, SummaryWithoutLightsHasNoLightsField) {
  const auto summary = pem::api::probe_summary(smooth(), {});
  ASSERT_TRUE(summary.ok());
  EXPECT_FALSE(pem::api::probe_summary_json(*summary, "p").contains("lights"));
}

TEST(ProbeQuery, PartitionIsAPngOfTheProbe) {
  const auto probe = smooth();
  const auto summary = pem::api::probe_summary(probe, {4, pem::SplitMethod::MedianEnergy});
  ASSERT_TRUE(summary.ok());
  const auto png = pem::api::partition_png(probe, *summary->lights);
  ASSERT_TRUE(png.ok()) << png.error().message;
  ASSERT_GT(png->size(), 8u);
  EXPECT_EQ((*png)[1], 'P');
  EXPECT_EQ((*png)[2], 'N');
}

TEST_F(GpuTest, SessionKeepsAProbesLightSetForTheNextQuery) {
  auto session = pem::api::RenderSession::create(gpu());
  ASSERT_TRUE(session.ok());
  const auto probe = smooth();
  const auto first = pem::api::probe_summary(**session, probe, {8, pem::SplitMethod::MedianEnergy});
  const auto second = pem::api::probe_summary(**session, probe, {8, pem::SplitMethod::MedianEnergy});
  ASSERT_TRUE(first.ok() && second.ok());
  EXPECT_EQ((*session)->stats().light_sets.builds, 1u);
  EXPECT_EQ((*session)->stats().light_sets.hits, 1u);
  EXPECT_EQ(first->lights->lights.size(), second->lights->lights.size());
}

TEST_F(GpuTest, PemLevelComesFromTheSessionsLightingCache) {
  auto session = pem::api::RenderSession::create(gpu());
  ASSERT_TRUE(session.ok());
  const auto probe = smooth();
  pem::api::PemLevelQuery query;
  query.lights = 4;
  query.light = 1;
  query.level = 0;
  query.pem.base_width = 32;
  const auto first = pem::api::pem_level(**session, probe, query);
  ASSERT_TRUE(first.ok()) << first.error().message;
  EXPECT_EQ(first->image.width, first->level->width);
  query.level = 1;
  EXPECT_TRUE(pem::api::pem_level(**session, probe, query).ok());
  EXPECT_EQ((*session)->stats().lighting.builds, 1u);
}

TEST_F(GpuTest, PemLevelPastTheStackIsAnInvalidArgument) {
  auto session = pem::api::RenderSession::create(gpu());
  ASSERT_TRUE(session.ok());
  pem::api::PemLevelQuery query;
  query.lights = 4;
  query.level = 63;
  query.pem.base_width = 32;
  const auto view = pem::api::pem_level(**session, smooth(), query);
  ASSERT_FALSE(view.ok());
  EXPECT_EQ(view.error().code, pem::ErrorCode::InvalidArgument);
}

TEST_F(GpuTest, ProbeAddedAsBytesIsFoundUnderItsKeyAndDecodedOnce) {
  auto session = pem::api::RenderSession::create(gpu());
  ASSERT_TRUE(session.ok());
  const auto bytes = exr_bytes(pem::testing::smooth_probe(64));
  const auto added = pem::api::add_probe(**session, "sha-1", bytes, "exr");
  ASSERT_TRUE(added.ok()) << added.error().message;
  EXPECT_TRUE(pem::api::add_probe(**session, "sha-1", bytes, "exr").ok());
  EXPECT_EQ((*session)->stats().probes.builds, 1u);
  EXPECT_EQ(pem::api::find_probe(**session, "sha-1"), *added);
  EXPECT_EQ(pem::api::find_probe(**session, "sha-2"), nullptr);
}

TEST_F(GpuTest, RenderWithAGivenProbeEqualsRenderingItsFile) {
  auto session = pem::api::RenderSession::create(gpu());
  ASSERT_TRUE(session.ok());
  pem::api::RenderRequest request;
  request.width = 32;
  request.height = 24;
  request.lights = 4;
  request.shadow_map_size = 128;
  const auto sky = pem::api::session_probe(**session, "default");
  ASSERT_TRUE(sky.ok());
  const auto given = pem::api::render(**session, request, **sky);
  const auto named = pem::api::render(**session, request);
  ASSERT_TRUE(given.ok() && named.ok());
  EXPECT_EQ(given->frame.pixels, named->frame.pixels);
  EXPECT_TRUE(given->validation.empty());
}

TEST_F(GpuTest, ReferenceRenderReusesTheSessionsProbeAndScene) {
  auto session = pem::api::RenderSession::create(gpu());
  ASSERT_TRUE(session.ok());
  pem::api::RenderRequest request;
  request.width = 8;
  request.height = 6;
  request.quality = pem::api::Quality::Reference;
  request.samples = 2;
  const auto first = pem::api::render(**session, request);
  const auto second = pem::api::render(**session, request);
  ASSERT_TRUE(first.ok() && second.ok()) << (first.ok() ? second.error().message : first.error().message);
  EXPECT_EQ((*session)->stats().probes.builds, 1u);
  EXPECT_EQ((*session)->stats().scenes.builds, 1u);
  EXPECT_EQ(first->frame.pixels, second->frame.pixels);
}

}  // namespace
