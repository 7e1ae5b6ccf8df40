#include "batch_events.hpp"

namespace pem::api {
namespace {

const char* event_name(BatchEventKind kind) {
  switch (kind) {
    case BatchEventKind::Started: return "started";
    case BatchEventKind::Done: return "done";
    case BatchEventKind::Failed: return "failed";
    case BatchEventKind::Skipped: return "skipped";
  }
  return "started";
}

nlohmann::json vec3_json(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

}  // namespace

nlohmann::json batch_start_json(size_t total, uint32_t jobs) {
  return {{"event", "start"}, {"total", total}, {"jobs", jobs}};
}

nlohmann::json batch_event_json(const BatchEvent& event) {
  nlohmann::json j{{"event", event_name(event.kind)},
                   {"index", event.item->index},
                   {"item", event.item->label},
                   {"output", event.item->output.string()},
                   {"done", event.counts.done},
                   {"failed", event.counts.failed},
                   {"skipped", event.counts.skipped},
                   {"total", event.counts.total},
                   {"elapsed", event.counts.seconds}};
  if (event.kind == BatchEventKind::Done || event.kind == BatchEventKind::Failed) j["seconds"] = event.item_seconds;
  if (event.camera)
    j["camera"] = {{"position", vec3_json(event.camera->position)},
                   {"target", vec3_json(event.camera->target)},
                   {"up", vec3_json(event.camera->up)},
                   {"yfov_deg", event.camera->yfov_deg}};
  if (!event.stages.empty()) {
    j["stages_ms"] = nlohmann::json::object();
    for (const auto& stage : event.stages) j["stages_ms"][stage.stage] = stage.seconds * 1e3;
  }
  if (event.error) j["error"] = {{"code", to_string(event.error->code)}, {"message", event.error->message}};
  return j;
}

nlohmann::json batch_summary_json(const BatchCounts& counts) {
  return {{"event", "summary"},       {"total", counts.total},     {"done", counts.done},
          {"failed", counts.failed}, {"skipped", counts.skipped}, {"seconds", counts.seconds}};
}

}  // namespace pem::api
