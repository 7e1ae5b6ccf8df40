#include "batch_runner.hpp"

#include <chrono>
#include <mutex>
#include <thread>
#include <utility>

#include "batch_output.hpp"
#include "named_view.hpp"
#include "scene_inputs.hpp"
#include "session_scenes.hpp"

namespace pem::api {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

struct Rendered {
  Camera camera;
  std::vector<std::string> notes;
  std::vector<StageTime> stages;
  std::vector<gpu::ValidationMessage> validation;
};

// The scene comes through the session first: a view needs its bounds, and the render
// that follows finds it loaded.
Expected<Rendered> render_item(RenderSession& session, const BatchItem& item) {
  auto mark = std::chrono::steady_clock::now();
  PEM_TRY(scene, session_scene(session, item.request.scene, item.request.material_override));
  const double scene_seconds = seconds_since(mark);
  RenderRequest request = item.request;
  request.camera = item.view ? framing_camera(scene->scene.bounds, *item.view, double(request.width) / request.height)
                             : view_camera(request.camera, scene->scene);
  PEM_TRY(result, render(session, request));
  for (StageTime& stage : result.stages)
    if (stage.stage == "scene") stage.seconds += scene_seconds;
  mark = std::chrono::steady_clock::now();
  PEM_TRY(bytes, encode_output(result.frame, request.output, request.background,
                               {{kRequestHashText, item.request_hash}}));
  result.stages.push_back({"encode", seconds_since(mark)});
  mark = std::chrono::steady_clock::now();
  PEM_CHECK(write_output_atomically(item.output, bytes));
  result.stages.push_back({"write", seconds_since(mark)});
  return Rendered{*request.camera, std::move(result.notes), std::move(result.stages), std::move(result.validation)};
}

class Batch {
 public:
  Batch(const std::vector<BatchItem>& items, const BatchProgress& progress)
      : items_(items), progress_(progress), start_(std::chrono::steady_clock::now()) {
    counts_.total = items.size();
  }

  // The next item to take, or null when none is left.
  const BatchItem* take() {
    std::lock_guard lock(mutex_);
    return next_ < items_.size() ? &items_[next_++] : nullptr;
  }

  void report(BatchEvent event) {
    std::lock_guard lock(mutex_);
    if (event.kind == BatchEventKind::Done) ++counts_.done;
    if (event.kind == BatchEventKind::Failed) ++counts_.failed;
    if (event.kind == BatchEventKind::Skipped) ++counts_.skipped;
    counts_.seconds = seconds_since(start_);
    event.counts = counts_;
    if (progress_) progress_(event);
  }

  BatchCounts counts() {
    std::lock_guard lock(mutex_);
    counts_.seconds = seconds_since(start_);
    return counts_;
  }

 private:
  const std::vector<BatchItem>& items_;
  const BatchProgress& progress_;
  const std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;
  size_t next_ = 0;
  BatchCounts counts_;
};

void run_items(RenderSession& session, Batch& batch, const BatchOptions& options) {
  while (const BatchItem* item = batch.take()) {
    if (options.resume && output_up_to_date(*item)) {
      batch.report({BatchEventKind::Skipped, item});
      continue;
    }
    batch.report({BatchEventKind::Started, item});
    const auto start = std::chrono::steady_clock::now();
    auto rendered = render_item(session, *item);
    BatchEvent event{rendered.ok() ? BatchEventKind::Done : BatchEventKind::Failed, item};
    event.item_seconds = seconds_since(start);
    if (rendered.ok()) {
      event.camera = rendered->camera;
      event.notes = std::move(rendered->notes);
      event.stages = std::move(rendered->stages);
      event.validation = std::move(rendered->validation);
    } else {
      event.error = rendered.error();
    }
    batch.report(std::move(event));
  }
}

}  // namespace

BatchCounts run_batch(RenderSession& session, const std::vector<BatchItem>& items, const BatchOptions& options,
                      const BatchProgress& progress) {
  remove_partial_outputs(items);
  Batch batch(items, progress);
  std::vector<std::jthread> workers;
  for (uint32_t i = 1; i < options.jobs && i < items.size(); ++i)
    workers.emplace_back([&] { run_items(session, batch, options); });
  run_items(session, batch, options);
  workers.clear();
  return batch.counts();
}

}  // namespace pem::api
