#pragma once
// A bounded queue in front of the renderer, with its own worker threads: HTTP threads only
// wait for results, so a slow render never holds the server's connection workers busy and
// overload is refused up front (429) instead of piling up.
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace pem::server {

using Clock = std::chrono::steady_clock;

// One piece of work and what became of it. The submitter waits on it; the worker runs it
// unless the deadline passed first, in which case it is abandoned without starting.
class QueuedTask {
 public:
  enum class State { Waiting, Running, Done, Abandoned };
  QueuedTask(std::function<void()> work, Clock::time_point deadline)
      : work_(std::move(work)), deadline_(deadline), enqueued_(Clock::now()) {}

  // Waits until the task is done or its deadline passes. Returns the state then: a task
  // still waiting at the deadline is abandoned and never runs.
  State wait();
  // Time between submission and start, once started.
  std::chrono::duration<double> queued_for() const;

 private:
  friend class RenderQueue;
  bool start();   // false when abandoned
  void finish();

  std::function<void()> work_;
  Clock::time_point deadline_, enqueued_, started_{};
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  State state_ = State::Waiting;
};

class RenderQueue {
 public:
  RenderQueue(size_t capacity, size_t workers);
  ~RenderQueue();  // finishes the queued and running work
  RenderQueue(const RenderQueue&) = delete;
  RenderQueue& operator=(const RenderQueue&) = delete;

  // nullptr when the queue is full or stopped.
  std::shared_ptr<QueuedTask> submit(std::function<void()> work, Clock::time_point deadline);
  size_t depth() const;
  size_t running() const;
  size_t capacity() const { return capacity_; }
  bool full() const { return depth() >= capacity_; }
  // Refuses new work and returns once everything accepted has run or been abandoned.
  void drain();

 private:
  void worker();

  const size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable available_;
  std::deque<std::shared_ptr<QueuedTask>> waiting_;
  size_t running_ = 0;
  bool stopping_ = false;
  std::vector<std::thread> workers_;
};

}  // namespace pem::server
