#include <iostream>
#include <string>

#include <gtest/gtest.h>

#include "gpu_test.hpp"

namespace pem::testing {
namespace {

std::unique_ptr<gpu::Context> g_context;
std::string g_error;
bool g_tried = false;

}  // namespace

gpu::Context* shared_gpu() {
  if (!g_tried) {
    g_tried = true;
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
}

void GpuTest::TearDown() {
  if (!ctx_) return;
  for (const auto& m : ctx_->take_validation_messages())
    ADD_FAILURE() << "Vulkan validation " << m.severity << ": " << m.text;
}

}  // namespace pem::testing

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  const int result = RUN_ALL_TESTS();
  pem::testing::g_context.reset();
  return result;
}
