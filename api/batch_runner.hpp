#pragma once
// A batch carried out: its items rendered through one session (so each probe's stacks
// are built once, each scene loaded once and its shadow maps reused by the views that
// keep the same lights),
// written atomically (batch_output.hpp), each failure reported and the rest carried on.
// The command line and the service are shells over run_batch: they choose the items
// (batch_manifest.hpp, scene_views.hpp), order and shard them (batch_plan.hpp) and show
// the events.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "batch_manifest.hpp"
#include "core/expected.hpp"
#include "frame/camera.hpp"
#include "gpu/validation_scope.hpp"
#include "render_job.hpp"
#include "render_session.hpp"

namespace pem::api {

struct BatchOptions {
  uint32_t jobs = 1;    // items in flight at once, all on the one session
  bool resume = false;  // skip the items whose output is up to date (output_up_to_date)
};

struct BatchCounts {
  size_t total = 0, done = 0, failed = 0, skipped = 0;
  double seconds = 0.0;  // since the batch started
  size_t finished() const { return done + failed + skipped; }
};

enum class BatchEventKind { Started, Done, Failed, Skipped };

struct BatchEvent {
  BatchEventKind kind = BatchEventKind::Started;
  const BatchItem* item = nullptr;
  BatchCounts counts;         // including this event
  double item_seconds = 0.0;  // Done, Failed: the item's wall time
  std::optional<Error> error;    // Failed: why
  std::optional<Camera> camera;  // Done: the camera it was seen through
  std::vector<std::string> notes;                  // Done: what the render did to its inputs
  std::vector<StageTime> stages;                   // Done: where its time went, encode and write last
  std::vector<gpu::ValidationMessage> validation;  // Done: the validation layer on its calls
};

// Called once per event, never two at a time (the runner holds a lock), from the thread
// that rendered the item: Started when an item begins, then one of Done, Failed (with its
// reason; the batch carries on) or Skipped (--resume: up to date).
using BatchProgress = std::function<void(const BatchEvent&)>;

// Renders `items` in their order (plan_batch's), `options.jobs` at a time, after removing
// the partial files that a killed run left beside their outputs. An item with a view is
// framed on its scene's bounds at the request's aspect (named_view.hpp).
BatchCounts run_batch(RenderSession& session, const std::vector<BatchItem>& items, const BatchOptions& options,
                      const BatchProgress& progress);

}  // namespace pem::api
