#pragma once
// A batch's events as JSON objects, one per line for wrappers (`pemrender batch --json`)
// and for a service streaming a batch's progress:
//   {"event": "start", "total": 100, "jobs": 2}
//   {"event": "started" | "done" | "failed" | "skipped", "index": 3, "item": "line 4",
//    "output": "/abs/a.png", "done": 3, "failed": 0, "skipped": 0, "total": 100,
//    "elapsed": 1.25, "seconds": 0.31 (done, failed), "camera": {...} (done),
//    "stages_ms": {"probe": 0.1, ..., "encode": 4.2, "write": 0.9} (done),
//    "error": {"code": "not found", "message": "..."} (failed)}
//   {"event": "summary", "total": 100, "done": 98, "failed": 2, "skipped": 0, "seconds": 21.3}
#include <cstddef>
#include <cstdint>

#include <nlohmann/json.hpp>

#include "batch_runner.hpp"

namespace pem::api {

nlohmann::json batch_start_json(size_t total, uint32_t jobs);
nlohmann::json batch_event_json(const BatchEvent& event);
nlohmann::json batch_summary_json(const BatchCounts& counts);

}  // namespace pem::api
