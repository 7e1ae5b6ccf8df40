#pragma once
// GPU tests share one Vulkan context per test process (created with the options of
// the environment: the suite sets PEM_VALIDATION=1). Any validation message raised
// during a test fails that test: the test's scope collects those of the test thread,
// the requests' scopes included.
#include <memory>
#include <optional>

#include <gtest/gtest.h>

#include "gpu/context.hpp"
#include "gpu/validation_scope.hpp"

namespace pem::testing {

gpu::Context* shared_gpu();     // null when no context could be made
const char* shared_gpu_error();  // why, when it could not

class GpuTest : public ::testing::Test {
 protected:
  void SetUp() override;
  void TearDown() override;
  gpu::Context& gpu() { return *ctx_; }

 private:
  gpu::Context* ctx_ = nullptr;
  std::optional<gpu::ValidationScope> scope_;
};

// GPU tests that also need a context whose storage range is capped
// (ContextOptions::max_storage_buffer_range), so the paths that split data over several
// buffers run on small inputs. A suite opens it in its SetUpTestSuite with open_capped;
// its validation messages fail the test as the shared context's do.
class CappedGpuTest : public GpuTest {
 protected:
  static void open_capped(VkDeviceSize range);
  static void TearDownTestSuite() { capped_.reset(); }
  void SetUp() override;
  void TearDown() override;
  gpu::Context& capped() { return *capped_; }

 private:
  static inline std::unique_ptr<gpu::Context> capped_;
};

}  // namespace pem::testing
