#include <atomic>
#include <chrono>
#include <cstdio>
#include <future>
#include <thread>

#include <gtest/gtest.h>

#include "device_slot.hpp"
#include "gpu_test.hpp"

namespace pem::testing {
namespace {

using server::DeviceSlot;

// The shared context, lent to the slot; `fail_opens` makes that many reopenings fail first,
// and `held` (when set) keeps a reopening waiting until it is released.
class DeviceSlotTest : public GpuTest {
 protected:
  void SetUp() override {
    GpuTest::SetUp();
    auto slot = DeviceSlot::open(
        [this]() -> Expected<std::shared_ptr<gpu::Context>> {
          if (opens++ > 0) {
            if (held) held->wait();
            if (fail_opens > 0) {
              --fail_opens;
              return make_error(ErrorCode::Gpu, "no device today");
            }
          }
          return std::shared_ptr<gpu::Context>(std::shared_ptr<void>(), &gpu());
        },
        {}, log);
    ASSERT_TRUE(slot.ok()) << slot.error().message;
    slot_ = std::move(*slot);
  }
  void TearDown() override {
    slot_.reset();
    std::fclose(log_file);
    GpuTest::TearDown();
  }

  // A lease that meets a lost device, reported and ended.
  void lose_device() {
    auto lease = slot_->acquire();
    ASSERT_TRUE(lease.ok());
    slot_->report(*lease, make_error(ErrorCode::DeviceLost, "GPU submission failed: VK_ERROR_DEVICE_LOST (-4)"));
  }

  std::FILE* log_file = std::tmpfile();
  server::AccessLog log{log_file};
  std::atomic<int> opens{0}, fail_opens{0};
  std::shared_future<void> const* held = nullptr;
  std::unique_ptr<DeviceSlot> slot_;
};

TEST_F(DeviceSlotTest, ALostDeviceIsReopenedBeforeTheNextLease) {
  lose_device();
  auto next = slot_->acquire();
  ASSERT_TRUE(next.ok()) << next.error().message;
  EXPECT_EQ(opens, 2);
  EXPECT_EQ(slot_->recreations(), 1u);
  EXPECT_EQ(slot_->unavailable(), "");
}

TEST_F(DeviceSlotTest, ATimedOutSubmissionReopensTheDeviceToo) {
  {
    auto lease = slot_->acquire();
    ASSERT_TRUE(lease.ok());
    slot_->report(*lease, make_error(ErrorCode::Timeout, "GPU work did not finish within 60000 ms"));
  }
  ASSERT_TRUE(slot_->acquire().ok());
  EXPECT_EQ(slot_->recreations(), 1u);
}

TEST_F(DeviceSlotTest, FailuresThatAreNotTheDevicesKeepIt) {
  {
    auto lease = slot_->acquire();
    ASSERT_TRUE(lease.ok());
    slot_->report(*lease, make_error(ErrorCode::InvalidArgument, "request.width: must be positive"));
    slot_->report(*lease, make_error(ErrorCode::OutOfMemory, "VK_ERROR_OUT_OF_DEVICE_MEMORY"));
  }
  ASSERT_TRUE(slot_->acquire().ok());
  EXPECT_EQ(opens, 1);
  EXPECT_EQ(slot_->recreations(), 0u);
}

TEST_F(DeviceSlotTest, TwoLeasesThatMeetOneLossReopenTheDeviceOnce) {
  {
    auto first = slot_->acquire();
    auto second = slot_->acquire();
    ASSERT_TRUE(first.ok() && second.ok());
    const Error lost = make_error(ErrorCode::DeviceLost, "VK_ERROR_DEVICE_LOST");
    slot_->report(*first, lost);
    slot_->report(*second, lost);
    // The recreation waits for both leases to end.
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    EXPECT_EQ(opens, 1);
  }
  ASSERT_TRUE(slot_->acquire().ok());
  EXPECT_EQ(slot_->recreations(), 1u);
}

TEST_F(DeviceSlotTest, TheDeviceIsUnavailableWhileItIsRecreated) {
  std::promise<void> release;
  const std::shared_future<void> gate = release.get_future().share();
  held = &gate;
  lose_device();
  EXPECT_NE(slot_->unavailable().find("being recreated after: GPU submission failed: VK_ERROR_DEVICE_LOST"),
            std::string::npos)
      << slot_->unavailable();
  auto waiting = std::async(std::launch::async, [&] { return slot_->acquire().ok(); });
  EXPECT_EQ(waiting.wait_for(std::chrono::milliseconds(50)), std::future_status::timeout);
  release.set_value();
  EXPECT_TRUE(waiting.get());
  EXPECT_EQ(slot_->unavailable(), "");
}

TEST_F(DeviceSlotTest, ADeviceThatCannotBeReopenedFailsLeasesUntilAnAttemptSucceeds) {
  fail_opens = 1;
  lose_device();
  auto refused = slot_->acquire();
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().code, ErrorCode::DeviceLost);
  EXPECT_NE(refused.error().message.find("no device today"), std::string::npos) << refused.error().message;
  // The refusal asked for another attempt, which this lease waits for.
  auto next = slot_->acquire();
  ASSERT_TRUE(next.ok()) << next.error().message;
  EXPECT_EQ(opens, 3);
  EXPECT_EQ(slot_->recreations(), 1u);
}

}  // namespace
}  // namespace pem::testing
