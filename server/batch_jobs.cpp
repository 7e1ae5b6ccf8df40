#include "batch_jobs.hpp"

#include <cstdio>
#include <random>

#include "atomic_file.hpp"
#include "render_work.hpp"
#include "service_state.hpp"

namespace pem::server {
namespace {

namespace fs = std::filesystem;

// Job ids are not guessable: a client sees only its own batches by their ids.
std::string random_id() {
  static std::mutex mutex;
  static std::mt19937_64 generator{std::random_device{}()};
  std::lock_guard lock(mutex);
  char text[33];
  std::snprintf(text, sizeof text, "%016llx%016llx", static_cast<unsigned long long>(generator()),
                static_cast<unsigned long long>(generator()));
  return text;
}

const char* to_string(BatchJobItemState state) {
  switch (state) {
    case BatchJobItemState::Waiting: return "waiting";
    case BatchJobItemState::Done: return "done";
    case BatchJobItemState::Failed: return "failed";
  }
  return "failed";
}

double seconds_between(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration<double>(to - from).count();
}

}  // namespace

const char* to_string(BatchState state) {
  switch (state) {
    case BatchState::Queued: return "queued";
    case BatchState::Running: return "running";
    case BatchState::Done: return "done";
    case BatchState::Cancelled: return "cancelled";
  }
  return "cancelled";
}

Expected<std::unique_ptr<BatchJobs>> BatchJobs::open(ServiceState& state, const fs::path& folder,
                                                     const BatchLimits& limits) {
  std::error_code ec;
  fs::remove_all(folder, ec);
  fs::create_directories(folder, ec);
  if (ec) return make_error(ErrorCode::Io, "cannot create the batch folder " + folder.string() + ": " + ec.message());
  std::unique_ptr<BatchJobs> jobs(new BatchJobs(state, folder, limits));
  jobs->thread_ = std::thread([j = jobs.get()] { j->worker(); });
  return jobs;
}

BatchJobs::~BatchJobs() {
  stop();
  if (thread_.joinable()) thread_.join();
}

void BatchJobs::stop() {
  std::lock_guard lock(mutex_);
  stopping_ = true;
  for (auto& [id, job] : jobs_) job->cancelled = true;
  wake_.notify_all();
}

Expected<std::shared_ptr<BatchJob>> BatchJobs::submit(std::vector<BatchJobItem> items) {
  auto job = std::make_shared<BatchJob>();
  job->id = random_id();
  job->folder = folder_ / job->id;
  job->items = std::move(items);
  std::error_code ec;
  fs::create_directories(job->folder, ec);
  if (ec) return make_error(ErrorCode::Io, "cannot create " + job->folder.string() + ": " + ec.message());
  std::lock_guard lock(mutex_);
  if (stopping_) return make_error(ErrorCode::Unsupported, "the service is shutting down");
  if (waiting_.size() >= limits_.waiting_jobs) {
    fs::remove_all(job->folder, ec);
    return make_error(ErrorCode::LimitExceeded,
                      std::to_string(waiting_.size()) + " batches are waiting already; retry when one is done");
  }
  jobs_[job->id] = job;
  waiting_.push_back(job);
  wake_.notify_all();
  return job;
}

std::shared_ptr<BatchJob> BatchJobs::find(const std::string& id) const {
  std::lock_guard lock(mutex_);
  const auto found = jobs_.find(id);
  return found == jobs_.end() ? nullptr : found->second;
}

bool BatchJobs::remove(const std::string& id) {
  std::shared_ptr<BatchJob> job;
  {
    std::lock_guard lock(mutex_);
    const auto found = jobs_.find(id);
    if (found == jobs_.end()) return false;
    job = found->second;
    jobs_.erase(found);
    std::erase(waiting_, job);
    std::erase(finished_, id);
  }
  job->cancelled = true;
  // A running job's worker writes no further file once it sees the flag; what it is
  // writing now lands in a folder that may already be gone, which it tolerates.
  std::error_code ec;
  fs::remove_all(job->folder, ec);
  return true;
}

void BatchJobs::worker() {
  for (;;) {
    std::shared_ptr<BatchJob> job;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || !waiting_.empty(); });
      if (stopping_) return;
      job = waiting_.front();
    }
    run(*job);
    std::lock_guard lock(mutex_);
    std::erase(waiting_, job);
    if (jobs_.count(job->id)) finished_.push_back(job->id);
    forget_old_jobs();
  }
}

void BatchJobs::forget_old_jobs() {
  while (finished_.size() > limits_.finished_jobs) {
    const auto found = jobs_.find(finished_.front());
    if (found != jobs_.end()) {
      std::error_code ec;
      fs::remove_all(found->second->folder, ec);
      jobs_.erase(found);
    }
    finished_.pop_front();
  }
}

void BatchJobs::run(BatchJob& job) {
  {
    std::lock_guard lock(job.mutex);
    job.state = BatchState::Running;
    job.started = Clock::now();
  }
  for (size_t i = 0; i < job.items.size() && !job.cancelled; ++i) render_item(job, i);
  std::lock_guard lock(job.mutex);
  job.state = job.cancelled ? BatchState::Cancelled : BatchState::Done;
  job.finished = Clock::now();
}

void BatchJobs::render_item(BatchJob& job, size_t index) {
  std::optional<AdmittedRender> admitted;
  {
    std::lock_guard lock(job.mutex);
    if (job.items[index].state != BatchJobItemState::Waiting) return;  // refused at admission
    admitted = job.items[index].admitted;
  }
  const auto fail = [&](const std::string& why) {
    std::lock_guard lock(job.mutex);
    job.items[index].state = BatchJobItemState::Failed;
    job.items[index].error = why;
  };
  std::optional<Expected<EncodedRender>> outcome;
  std::shared_ptr<QueuedTask> task;
  // A full queue means interactive renders are busy: wait for a place rather than fail.
  while (!job.cancelled) {
    task = state_.queue->submit([&] { outcome = run_render(state_, *admitted); },
                                Clock::now() + state_.options.deadline);
    if (task || state_.draining) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (!task) return fail(job.cancelled ? "the batch was cancelled" : "the service is shutting down");
  if (task->wait() == QueuedTask::State::Abandoned) return fail("the render could not start within the deadline");
  if (!outcome->ok()) return fail(render_problem(outcome->error()).detail);
  const EncodedRender& render = **outcome;
  {
    std::lock_guard lock(job.mutex);
    if (job.output_bytes + render.bytes.size() > state_.options.budgets.result_bytes) {
      job.items[index].state = BatchJobItemState::Failed;
      job.items[index].error = "the batch's images would pass the result budget of " +
                               std::to_string(state_.options.budgets.result_bytes) + " bytes";
      return;
    }
  }
  const fs::path file = job.folder / job.items[index].output;
  std::error_code ec;
  fs::create_directories(file.parent_path(), ec);
  if (job.cancelled) return;
  if (auto written = api::write_file_atomically(file, render.bytes); !written.ok()) return fail(written.error().message);
  std::lock_guard lock(job.mutex);
  job.items[index].state = BatchJobItemState::Done;
  job.items[index].render_ms = render.render_ms;
  job.items[index].bytes = render.bytes.size();
  job.output_bytes += render.bytes.size();
}

nlohmann::json batch_json(const BatchJob& job) {
  std::lock_guard lock(job.mutex);
  size_t done = 0, failed = 0;
  nlohmann::json items = nlohmann::json::array();
  for (const auto& item : job.items) {
    done += item.state == BatchJobItemState::Done;
    failed += item.state == BatchJobItemState::Failed;
    nlohmann::json j{{"output", item.output}, {"state", to_string(item.state)}};
    if (item.state == BatchJobItemState::Failed) j["error"] = item.error;
    if (item.state == BatchJobItemState::Done) j["render_ms"] = item.render_ms, j["bytes"] = item.bytes;
    items.push_back(std::move(j));
  }
  const Clock::time_point end = job.finished != Clock::time_point{} ? job.finished : Clock::now();
  const double elapsed = job.started != Clock::time_point{} ? seconds_between(job.started, end) : 0.0;
  return {{"id", job.id},
          {"state", to_string(job.state)},
          {"total", job.items.size()},
          {"done", done},
          {"failed", failed},
          {"elapsed_s", elapsed},
          {"outputs", "/v1/batch/" + job.id + "/outputs.zip"},
          {"items", std::move(items)}};
}

}  // namespace pem::server
