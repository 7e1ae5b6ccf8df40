#include <barrier>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "gpu/buffer.hpp"
#include "gpu/context.hpp"
#include "gpu/image.hpp"
#include "gpu/validation_scope.hpp"
#include "gpu_test.hpp"

namespace {

using pem::testing::GpuTest;

TEST_F(GpuTest, ContextChoosesADeviceAndReportsIt) {
  EXPECT_FALSE(gpu().info().name.empty());
  EXPECT_FALSE(gpu().info().type.empty());
  EXPECT_GE(gpu().info().api_version, VK_API_VERSION_1_1);
}

TEST_F(GpuTest, SuiteRunsWithTheValidationLayer) {
  EXPECT_TRUE(gpu().validation_enabled()) << "the test suite must run with PEM_VALIDATION=1";
}

TEST_F(GpuTest, BufferRoundTripsBytesThroughTheDevice) {
  auto buffer = pem::gpu::Buffer::create(gpu(), 1024 * sizeof(float));
  ASSERT_TRUE(buffer.ok()) << buffer.error().message;
  std::vector<float> values(1024);
  for (size_t i = 0; i < values.size(); ++i) values[i] = float(i) * 0.5f - 17.0f;
  ASSERT_TRUE(buffer->upload(std::span<const float>(values)).ok());
  auto back = buffer->download_as<float>(values.size());
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(*back, values);
}

TEST_F(GpuTest, UploadPastTheEndIsAnErrorNotACrash) {
  auto buffer = pem::gpu::Buffer::create(gpu(), 16);
  ASSERT_TRUE(buffer.ok());
  std::vector<float> values(8, 1.0f);
  const auto status = buffer->upload(std::span<const float>(values));
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.error().code, pem::ErrorCode::Internal);
}

TEST(GpuContext, UnknownDeviceFilterIsAClearErrorListingTheDevices) {
  pem::gpu::ContextOptions options;
  options.device_filter = "no-such-device-name";
  auto ctx = pem::gpu::Context::create(options);
  ASSERT_FALSE(ctx.ok());
  EXPECT_NE(ctx.error().message.find("no-such-device-name"), std::string::npos);
  EXPECT_NE(ctx.error().message.find("devices:"), std::string::npos);
}

TEST(GpuContext, DeviceFilterMatchesCaseInsensitively) {
  auto any = pem::gpu::Context::create({});
  ASSERT_TRUE(any.ok()) << any.error().message;
  std::string name = (*any)->info().name;
  for (auto& c : name) c = char(std::toupper(static_cast<unsigned char>(c)));
  pem::gpu::ContextOptions options;
  options.device_filter = name.substr(0, 4);
  auto chosen = pem::gpu::Context::create(options);
  ASSERT_TRUE(chosen.ok()) << chosen.error().message;
  EXPECT_EQ((*chosen)->info().name, (*any)->info().name);
}

// A zero-sized buffer breaks VUID-VkBufferCreateInfo-size-00912: the layer must say so.
void create_buffer(pem::gpu::Context& ctx, VkDeviceSize size) {
  VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  info.size = size;
  info.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
  VkBuffer buffer = VK_NULL_HANDLE;
  if (vkCreateBuffer(ctx.device(), &info, nullptr, &buffer) == VK_SUCCESS) vkDestroyBuffer(ctx.device(), buffer, nullptr);
}

TEST_F(GpuTest, ValidationLayerCapturesMisuse) {
  pem::gpu::ValidationScope scope;
  create_buffer(gpu(), 0);
  const auto messages = scope.take();
  ASSERT_FALSE(messages.empty());
  EXPECT_EQ(messages.front().severity, "error");
}

TEST_F(GpuTest, ValidationMessageOutsideEveryScopeIsUnattributed) {
  std::thread([&] { create_buffer(gpu(), 0); }).join();
  const auto messages = gpu().take_validation_messages();
  ASSERT_FALSE(messages.empty());
  EXPECT_EQ(messages.front().severity, "error");
}

TEST_F(GpuTest, ValidationMessagesGoOnlyToTheScopeOfTheThreadThatCausedThem) {
  std::barrier both_open(2), both_done(2);
  std::vector<pem::gpu::ValidationMessage> misuse, valid;
  std::thread misusing([&] {
    pem::gpu::ValidationScope scope;
    both_open.arrive_and_wait();
    create_buffer(gpu(), 0);
    both_done.arrive_and_wait();
    misuse = scope.take();
  });
  std::thread correct([&] {
    pem::gpu::ValidationScope scope;
    both_open.arrive_and_wait();
    create_buffer(gpu(), 256);
    both_done.arrive_and_wait();
    valid = scope.take();
  });
  misusing.join();
  correct.join();
  EXPECT_FALSE(misuse.empty());
  EXPECT_TRUE(valid.empty());
  EXPECT_TRUE(gpu().take_validation_messages().empty());
}

TEST_F(GpuTest, ClosedScopePassesItsMessagesToTheEnclosingScope) {
  pem::gpu::ValidationScope outer;
  {
    pem::gpu::ValidationScope inner;
    create_buffer(gpu(), 0);
    EXPECT_FALSE(inner.messages().empty());
    EXPECT_TRUE(outer.messages().empty());
  }
  EXPECT_FALSE(outer.take().empty());
}

TEST(GpuContext, MessagesLeftAtTeardownGoToTheLogSink) {
  auto options = pem::gpu::context_options_from_environment();
  if (!options.validation) GTEST_SKIP() << "needs PEM_VALIDATION=1";
  std::vector<std::string> lines;
  options.log = [&](pem::LogLevel level, std::string_view text) {
    lines.push_back(std::string(pem::log_level_name(level)) + ": " + std::string(text));
  };
  {
    auto ctx = pem::gpu::Context::create(options);
    ASSERT_TRUE(ctx.ok()) << ctx.error().message;
    create_buffer(**ctx, 0);
  }
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.front().rfind("error: Vulkan validation error", 0), 0u) << lines.front();
}

TEST_F(GpuTest, DeviceImageRoundTripsFloatTexelsBitExactly) {
  auto image = pem::gpu::DeviceImage::create(gpu(), 13, 7, VK_FORMAT_R32G32B32A32_SFLOAT,
                                             VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT);
  ASSERT_TRUE(image.ok()) << image.error().message;
  std::vector<float> texels(13 * 7 * 4);
  for (size_t i = 0; i < texels.size(); ++i) texels[i] = float(i) * 1.25e3f - 1e-30f;
  ASSERT_TRUE(image->upload(std::as_bytes(std::span<const float>(texels))).ok());
  std::vector<float> back(texels.size());
  ASSERT_TRUE(image->download(std::as_writable_bytes(std::span<float>(back))).ok());
  EXPECT_EQ(back, texels);
}

TEST_F(GpuTest, BufferLargerThanTheDeviceHeapIsAnOutOfMemoryError) {
  auto buffer = pem::gpu::Buffer::create(gpu(), VkDeviceSize(1) << 52, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  ASSERT_FALSE(buffer.ok());
  EXPECT_EQ(buffer.error().code, pem::ErrorCode::OutOfMemory) << buffer.error().message;
}

}  // namespace
