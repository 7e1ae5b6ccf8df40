#pragma once
// The device the service renders on and the render session over it, reopened after the
// device is lost or a submission times out: the request that met the fault gets its 503, and
// the next render runs on a fresh device. GPU work holds a Lease; a recreation waits until
// every lease has ended, and new leases wait for the recreation, so no render ever uses a
// dead device. The session's host data (decoded probes, lights, PEM stacks) is kept.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <utility>

#include "access_log.hpp"
#include "core/expected.hpp"
#include "gpu/context.hpp"
#include "render_session.hpp"

namespace pem::server {

// Opens the device: at start, and again after each loss. A caller that keeps the device
// itself (the in-process tests) hands out a shared_ptr that does not own it.
using DeviceOpener = std::function<Expected<std::shared_ptr<gpu::Context>>()>;

class DeviceSlot {
 public:
  static Expected<std::unique_ptr<DeviceSlot>> open(DeviceOpener opener, const api::SessionOptions& session,
                                                    AccessLog& log);
  ~DeviceSlot();  // waits for a recreation under way
  DeviceSlot(const DeviceSlot&) = delete;
  DeviceSlot& operator=(const DeviceSlot&) = delete;

  // Use of the device by one piece of work; the device outlives it.
  class Lease {
   public:
    Lease(Lease&& other) noexcept : slot_(std::exchange(other.slot_, nullptr)), generation_(other.generation_) {}
    Lease& operator=(Lease&&) = delete;
    ~Lease();
    api::RenderSession& session() const { return *slot_->session_; }

   private:
    friend class DeviceSlot;
    Lease(DeviceSlot* slot, uint64_t generation) : slot_(slot), generation_(generation) {}
    DeviceSlot* slot_;
    uint64_t generation_;
  };

  // Waits while the device is being recreated. DeviceLost when it could not be reopened;
  // the next call waits for another attempt.
  Expected<Lease> acquire();
  // After work under `lease` failed: a lost device or a timed-out submission has the device
  // recreated, once, by whichever lease on it reports first.
  void report(const Lease& lease, const Error& error);

  // Host caches and statistics need no lease: the session object itself is never replaced.
  api::RenderSession& session() const { return *session_; }
  // Why the device is not usable now (being recreated, or could not be reopened); empty if it is.
  std::string unavailable() const;
  gpu::DeviceInfo info() const;
  uint64_t recreations() const;

 private:
  DeviceSlot(DeviceOpener opener, AccessLog& log) : opener_(std::move(opener)), log_(log) {}
  void recover();
  void recreate(std::unique_lock<std::mutex>& lock);

  DeviceOpener opener_;
  AccessLog& log_;
  std::unique_ptr<api::RenderSession> session_;
  mutable std::mutex mutex_;  // guards everything below
  std::condition_variable changed_;
  std::shared_ptr<gpu::Context> ctx_;
  uint64_t generation_ = 0, recreations_ = 0;
  size_t users_ = 0;
  bool wanted_ = false;    // a recreation is asked for or under way: new leases wait
  std::string reason_;     // the error that asked for it
  std::string broken_;     // the last reopening failed: why
  bool stopping_ = false;
  std::thread recoverer_;  // last: started once everything above exists
};

}  // namespace pem::server
