#include "device_slot.hpp"

namespace pem::server {
namespace {

// Between attempts to reopen a device that failed to open, when no render asks sooner.
constexpr std::chrono::seconds kRetry{1};

}  // namespace

Expected<std::unique_ptr<DeviceSlot>> DeviceSlot::open(DeviceOpener opener, const api::SessionOptions& session,
                                                       AccessLog& log) {
  std::unique_ptr<DeviceSlot> slot(new DeviceSlot(std::move(opener), log));
  PEM_TRY(ctx, slot->opener_());
  PEM_TRY(render_session, api::RenderSession::create(*ctx, session));
  slot->ctx_ = std::move(ctx);
  slot->session_ = std::move(render_session);
  slot->recoverer_ = std::thread([s = slot.get()] { s->recover(); });
  return slot;
}

DeviceSlot::~DeviceSlot() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    changed_.notify_all();
  }
  if (recoverer_.joinable()) recoverer_.join();
  session_.reset();  // its scenes, shadow maps and pipeline before the device they live on
}

DeviceSlot::Lease::~Lease() {
  if (!slot_) return;
  std::lock_guard lock(slot_->mutex_);
  --slot_->users_;
  slot_->changed_.notify_all();
}

Expected<DeviceSlot::Lease> DeviceSlot::acquire() {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return stopping_ || !wanted_; });
  if (!broken_.empty()) {
    wanted_ = true;
    changed_.notify_all();
    return make_error(ErrorCode::DeviceLost,
                      "the device could not be reopened (" + broken_ + "); another attempt is under way");
  }
  ++users_;
  return Lease(this, generation_);
}

void DeviceSlot::report(const Lease& lease, const Error& error) {
  if (error.code != ErrorCode::DeviceLost && error.code != ErrorCode::Timeout) return;
  {
    std::lock_guard lock(mutex_);
    if (lease.generation_ != generation_ || wanted_) return;  // already being recreated
    wanted_ = true;
    reason_ = error.message;
    changed_.notify_all();
  }
  log_.event("device_lost", {{"code", to_string(error.code)}, {"error", error.message}});
}

std::string DeviceSlot::unavailable() const {
  std::lock_guard lock(mutex_);
  if (wanted_) return "the device is being recreated after: " + reason_;
  if (!broken_.empty()) return "the device could not be reopened: " + broken_;
  return {};
}

gpu::DeviceInfo DeviceSlot::info() const {
  std::lock_guard lock(mutex_);
  return ctx_->info();
}

uint64_t DeviceSlot::recreations() const {
  std::lock_guard lock(mutex_);
  return recreations_;
}

void DeviceSlot::recover() {
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    if (broken_.empty())
      changed_.wait(lock, [&] { return stopping_ || wanted_; });
    else if (!changed_.wait_for(lock, kRetry, [&] { return stopping_ || wanted_; }))
      wanted_ = true;
    if (!stopping_) recreate(lock);
  }
}

void DeviceSlot::recreate(std::unique_lock<std::mutex>& lock) {
  changed_.wait(lock, [&] { return users_ == 0; });
  // No lease can start while wanted_ is set, so the session is ours until it is cleared.
  lock.unlock();
  const auto start = std::chrono::steady_clock::now();
  auto fresh = opener_();
  if (fresh.ok()) session_->replace_device(**fresh);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  std::shared_ptr<gpu::Context> old;
  lock.lock();
  if (fresh.ok()) {
    old = std::exchange(ctx_, std::move(*fresh));
    ++generation_;
    ++recreations_;
    broken_.clear();
  } else {
    broken_ = fresh.error().message;
  }
  wanted_ = false;
  changed_.notify_all();
  const std::string name = ctx_->info().name;
  const uint64_t count = recreations_;
  lock.unlock();
  old.reset();  // closing the old device may take a while: outside the lock
  if (fresh.ok())
    log_.event("device_recreated", {{"device", name}, {"ms", ms}, {"recreations", count}});
  else
    log_.event("device_reopen_failed", {{"error", fresh.error().message}, {"ms", ms}});
  lock.lock();
}

}  // namespace pem::server
