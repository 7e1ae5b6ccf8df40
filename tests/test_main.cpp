#include <dlfcn.h>

#include <iostream>
#include <string>

#include <gtest/gtest.h>

#include "gpu_test.hpp"

namespace pem::testing {
namespace {

std::unique_ptr<gpu::Context> g_context;
std::string g_error;
bool g_tried = false;

// The Vulkan loader unloads the layer and the driver with each instance, and the driver's
// static allocations would then look leaked to LeakSanitizer: their roots lived in the
// unmapped library. Kept mapped, they stay reachable. Where either library is absent this
// does nothing. Done on the first context, not at start: loading the driver (and LLVM)
// costs a case that needs no GPU most of its run.
void keep_vulkan_libraries_loaded() {
  static const bool loaded = [] {
    dlopen("libVkLayer_khronos_validation.so", RTLD_NOW | RTLD_NODELETE);
    dlopen("libvulkan_lvp.so", RTLD_NOW | RTLD_NODELETE);
    return true;
  }();
  (void)loaded;
}

}  // namespace

gpu::Context* shared_gpu() {
  if (!g_tried) {
    g_tried = true;
    keep_vulkan_libraries_loaded();
    auto ctx = gpu::Context::create(gpu::context_options_from_environment());
    if (ctx.ok())
      g_context = std::move(ctx).value();
    else
      g_error = ctx.error().message;
  }
  return g_context.get();
}

const char* shared_gpu_error() { return g_error.c_str(); }

void GpuTest::SetUp() {
  ctx_ = shared_gpu();
  ASSERT_NE(ctx_, nullptr) << "no Vulkan context: " << shared_gpu_error();
  ctx_->take_validation_messages();
  scope_.emplace();
}

void GpuTest::TearDown() {
  if (!ctx_) return;
  std::vector<gpu::ValidationMessage> messages = scope_->take();
  scope_.reset();
  for (auto& m : ctx_->take_validation_messages()) messages.push_back(std::move(m));
  for (const auto& m : messages) ADD_FAILURE() << "Vulkan validation " << m.severity << ": " << m.text;
}

void CappedGpuTest::open_capped(VkDeviceSize range) {
  keep_vulkan_libraries_loaded();
  auto options = gpu::context_options_from_environment();
  options.max_storage_buffer_range = range;
  auto ctx = gpu::Context::create(options);
  if (ctx.ok()) capped_ = std::move(ctx).value();
}

void CappedGpuTest::SetUp() {
  GpuTest::SetUp();
  ASSERT_NE(capped_, nullptr) << "no capped Vulkan context";
  capped_->take_validation_messages();
}

void CappedGpuTest::TearDown() {
  GpuTest::TearDown();
  if (!capped_) return;
  for (const auto& m : capped_->take_validation_messages())
    ADD_FAILURE() << "Vulkan validation (capped context) " << m.severity << ": " << m.text;
}

}  // namespace pem::testing

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  const int result = RUN_ALL_TESTS();
  pem::testing::g_context.reset();
  return result;
}
