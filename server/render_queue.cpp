#include "render_queue.hpp"

#include <algorithm>

namespace pem::server {

QueuedTask::State QueuedTask::wait() {
  std::unique_lock lock(mutex_);
  changed_.wait_until(lock, deadline_, [&] { return state_ == State::Done || state_ == State::Abandoned; });
  if (state_ == State::Waiting) state_ = State::Abandoned;
  if (state_ == State::Running) changed_.wait(lock, [&] { return state_ == State::Done; });
  return state_;
}

std::chrono::duration<double> QueuedTask::queued_for() const {
  std::lock_guard lock(mutex_);
  return started_ == Clock::time_point{} ? Clock::now() - enqueued_ : started_ - enqueued_;
}

bool QueuedTask::start() {
  std::lock_guard lock(mutex_);
  if (state_ != State::Waiting || Clock::now() >= deadline_) {
    state_ = State::Abandoned;
    changed_.notify_all();
    return false;
  }
  state_ = State::Running;
  started_ = Clock::now();
  return true;
}

void QueuedTask::finish() {
  std::lock_guard lock(mutex_);
  state_ = State::Done;
  changed_.notify_all();
}

RenderQueue::RenderQueue(size_t capacity, size_t workers) : capacity_(capacity) {
  for (size_t i = 0; i < std::max<size_t>(workers, 1); ++i) workers_.emplace_back([this] { worker(); });
}

RenderQueue::~RenderQueue() { drain(); }

std::shared_ptr<QueuedTask> RenderQueue::submit(std::function<void()> work, Clock::time_point deadline) {
  std::lock_guard lock(mutex_);
  if (stopping_ || waiting_.size() >= capacity_) return nullptr;
  auto task = std::make_shared<QueuedTask>(std::move(work), deadline);
  waiting_.push_back(task);
  available_.notify_one();
  return task;
}

size_t RenderQueue::depth() const {
  std::lock_guard lock(mutex_);
  return waiting_.size();
}

size_t RenderQueue::running() const {
  std::lock_guard lock(mutex_);
  return running_;
}

void RenderQueue::drain() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    available_.notify_all();
  }
  for (std::thread& t : workers_)
    if (t.joinable()) t.join();
}

void RenderQueue::worker() {
  for (;;) {
    std::shared_ptr<QueuedTask> task;
    {
      std::unique_lock lock(mutex_);
      available_.wait(lock, [&] { return stopping_ || !waiting_.empty(); });
      if (waiting_.empty()) return;  // stopping, and nothing left to run
      task = std::move(waiting_.front());
      waiting_.pop_front();
      ++running_;
    }
    if (task->start()) {
      task->work_();
      task->finish();
    }
    std::lock_guard lock(mutex_);
    --running_;
  }
}

}  // namespace pem::server
