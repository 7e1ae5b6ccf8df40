#pragma once
// Batches sent to POST /v1/batch. Each item is admitted like a POST /v1/renders body when
// the batch arrives (a bad item fails alone, naming why), then rendered by one batch
// worker through the render queue, one item at a time: a batch never holds more than one
// of the queue's places, so interactive renders keep their share of the device. Images go
// to the job's folder until the job is deleted or pushed out by newer finished jobs.
#include <atomic>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/expected.hpp"
#include "render_admission.hpp"
#include "render_queue.hpp"

namespace pem::server {

struct ServiceState;

enum class BatchJobItemState { Waiting, Done, Failed };
enum class BatchState { Queued, Running, Done, Cancelled };

struct BatchJobItem {
  std::string output;                      // the file's name in the zip, e.g. "helmet/front.png"
  std::optional<AdmittedRender> admitted;  // absent when admission refused the item
  BatchJobItemState state = BatchJobItemState::Waiting;
  std::string error;                       // why it failed
  double render_ms = 0;
  size_t bytes = 0;
};

struct BatchJob {
  std::string id;
  std::filesystem::path folder;
  Clock::time_point created = Clock::now();
  std::atomic<bool> cancelled{false};

  mutable std::mutex mutex;  // guards what follows
  std::vector<BatchJobItem> items;
  BatchState state = BatchState::Queued;
  Clock::time_point started{}, finished{};
  size_t output_bytes = 0;
};

struct BatchLimits {
  size_t items = 1000;           // per batch
  size_t waiting_jobs = 8;       // queued and running; one more is refused (429)
  size_t finished_jobs = 16;     // kept for their outputs; the oldest beyond are deleted
};

class BatchJobs {
 public:
  // `folder` is cleared: outputs of an earlier run are not served again.
  static Expected<std::unique_ptr<BatchJobs>> open(ServiceState& state, const std::filesystem::path& folder,
                                                   const BatchLimits& limits = {});
  ~BatchJobs();  // stops the worker after its current item
  BatchJobs(const BatchJobs&) = delete;
  BatchJobs& operator=(const BatchJobs&) = delete;

  // LimitExceeded when too many jobs are waiting.
  Expected<std::shared_ptr<BatchJob>> submit(std::vector<BatchJobItem> items);
  std::shared_ptr<BatchJob> find(const std::string& id) const;
  // Cancels the job if it runs and deletes it with its outputs; false for an unknown id.
  bool remove(const std::string& id);
  // Stops taking jobs; the running one stops after its current item.
  void stop();
  const BatchLimits& limits() const { return limits_; }

 private:
  BatchJobs(ServiceState& state, std::filesystem::path folder, const BatchLimits& limits)
      : state_(state), folder_(std::move(folder)), limits_(limits) {}
  void worker();
  void run(BatchJob& job);
  void render_item(BatchJob& job, size_t index);
  void forget_old_jobs();

  ServiceState& state_;
  const std::filesystem::path folder_;
  const BatchLimits limits_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::map<std::string, std::shared_ptr<BatchJob>> jobs_;
  std::deque<std::shared_ptr<BatchJob>> waiting_;
  std::deque<std::string> finished_;  // ids, oldest first
  bool stopping_ = false;
  std::thread thread_;
};

// The job's progress: {id, state, total, done, failed, elapsed_s, items: [...]} (openapi.yaml).
nlohmann::json batch_json(const BatchJob& job);
const char* to_string(BatchState state);

}  // namespace pem::server
