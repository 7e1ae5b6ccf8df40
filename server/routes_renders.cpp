#include <chrono>
#include <cstdio>

#include <httplib.h>

#include "core/json_text.hpp"
#include "render_admission.hpp"
#include "render_work.hpp"
#include "routes.hpp"

namespace pem::server {
namespace {

std::string stage_token(std::string stage) {
  for (char& c : stage)
    if (c == ' ') c = '-';
  return stage;
}

// Server-Timing (W3C): one metric per stage, in milliseconds.
std::string server_timing(const std::vector<api::StageTime>& stages) {
  std::string out;
  for (const auto& s : stages) {
    char item[96];
    std::snprintf(item, sizeof item, "%s;dur=%.1f", stage_token(s.stage).c_str(), s.seconds * 1e3);
    out += (out.empty() ? "" : ", ") + std::string(item);
  }
  return out;
}

void send_render(httplib::Response& res, const EncodedRender& r, const std::string& etag, double queue_seconds,
                 bool from_results, RequestContext& ctx) {
  std::vector<api::StageTime> stages{{"queue", queue_seconds}};
  stages.insert(stages.end(), r.stages.begin(), r.stages.end());
  res.status = 200;
  res.set_header("ETag", etag);
  res.set_header("Cache-Control", "private, max-age=0, must-revalidate");
  res.set_header("X-Render-Ms", std::to_string(int64_t(r.render_ms + 0.5)));
  if (r.pem_cache_hit) res.set_header("X-PEM-Cache", *r.pem_cache_hit ? "hit" : "miss");
  res.set_header("X-Result-Cache", from_results ? "hit" : "miss");
  res.set_header("Server-Timing", server_timing(stages));
  res.set_content(std::string(reinterpret_cast<const char*>(r.bytes.data()), r.bytes.size()), r.content_type);
  nlohmann::json ms = nlohmann::json::object();
  for (const auto& s : stages) ms[stage_token(s.stage)] = s.seconds * 1e3;
  ctx.log["stages_ms"] = ms;
  ctx.log["result_cache"] = from_results ? "hit" : "miss";
  if (r.pem_cache_hit) ctx.log["pem_cache"] = *r.pem_cache_hit ? "hit" : "miss";
}

bool matches_etag(const std::string& if_none_match, const std::string& etag) {
  if (if_none_match == "*") return true;
  size_t start = 0;
  while (start < if_none_match.size()) {
    const size_t end = std::min(if_none_match.find(',', start), if_none_match.size());
    std::string tag = if_none_match.substr(start, end - start);
    tag.erase(0, tag.find_first_not_of(" \t"));
    tag.erase(tag.find_last_not_of(" \t") + 1);
    if (tag.rfind("W/", 0) == 0) tag = tag.substr(2);
    if (tag == etag) return true;
    start = end + 1;
  }
  return false;
}

void render_admitted(ServiceState& state, const AdmittedRender& admitted, const httplib::Request& req,
                     httplib::Response& res, RequestContext& ctx) {
  ctx.log["scene"] = admitted.scene_id;
  ctx.log["probe"] = admitted.probe_id;
  if (matches_etag(req.get_header_value("If-None-Match"), admitted.etag)) {
    res.status = 304;
    res.set_header("ETag", admitted.etag);
    return;
  }
  if (state.results->contains(admitted.etag)) {
    auto cached = state.results->get_or_build(admitted.etag, [] {
      return Expected<std::pair<std::shared_ptr<const EncodedRender>, size_t>>(
          make_error(ErrorCode::Internal, "evicted between lookup and use"));
    });
    if (cached.ok()) return send_render(res, **cached, admitted.etag, 0.0, true, ctx);
  }

  std::optional<Expected<EncodedRender>> outcome;
  const auto deadline = Clock::now() + state.options.deadline;
  auto task = state.queue->submit([&state, &admitted, &outcome] { outcome = run_render(state, admitted); }, deadline);
  if (!task) {
    state.metrics.count_refusal("queue_full");
    res.set_header("Retry-After", "1");
    return send_problem(res, problem(429, "the render queue is full (" + std::to_string(state.queue->capacity()) +
                                              " waiting); retry after a second"));
  }
  if (task->wait() == QueuedTask::State::Abandoned) {
    state.metrics.count_refusal("deadline");
    res.set_header("Retry-After", "1");
    return send_problem(res, problem(503, "the render could not start within the deadline of " +
                                              std::to_string(state.options.deadline.count()) + " ms"));
  }
  const double queued = task->queued_for().count();
  state.metrics.observe_stage("queue", queued);
  if (!outcome->ok()) {
    const Problem failed = render_problem(outcome->error());
    if (failed.status == 503) res.set_header("Retry-After", "1");
    return send_problem(res, failed);
  }
  for (const auto& s : (*outcome)->stages) state.metrics.observe_stage(s.stage, s.seconds);
  auto shared = std::make_shared<const EncodedRender>(std::move(**outcome));
  (void)state.results->get_or_build(admitted.etag, [&] {
    return Expected<std::pair<std::shared_ptr<const EncodedRender>, size_t>>(
        std::pair{shared, shared->bytes.size() + sizeof(EncodedRender)});
  });
  send_render(res, *shared, admitted.etag, queued, false, ctx);
}

void admit_and_render(ServiceState& state, const std::string& body, const httplib::Request& req,
                      httplib::Response& res, RequestContext& ctx) {
  const Admission admission = admit_render(state, body, req.get_header_value("Accept"));
  if (admission.refusal) {
    if (admission.refusal->status == 413) state.metrics.count_refusal("over_limit");
    return send_problem(res, *admission.refusal);
  }
  render_admitted(state, *admission.render, req, res, ctx);
}

}  // namespace

std::vector<Route> render_routes(ServiceState& state) {
  return {
      {"POST", "/v1/renders", "POST /v1/renders",
       [&state](const httplib::Request& req, httplib::Response& res, RequestContext& ctx) {
         if (media_type(req) != "application/json")
           return send_problem(res, problem(415, "a render request is sent as application/json"));
         admit_and_render(state, req.body, req, res, ctx);
       }},
      // One call for curl users: the scene, the probe and the request as multipart parts;
      // other parts are files the scene's glTF names.
      {"POST", "/v1/render", "POST /v1/render",
       [&state](const httplib::Request& req, httplib::Response& res, RequestContext& ctx) {
         if (media_type(req) != "multipart/form-data")
           return send_problem(res, problem(415, "POST /v1/render takes multipart/form-data with parts scene, "
                                                 "probe and request"));
         nlohmann::json request = nlohmann::json::object();
         if (req.has_file("request")) {
           auto parsed = parse_json(req.get_file_value("request").content, "part \"request\"");
           if (!parsed.ok()) return send_problem(res, problem(400, parsed.error().message));
           request = std::move(*parsed);
           if (!request.is_object()) return send_problem(res, problem(400, "part \"request\" must be a JSON object"));
         }
         if (req.has_file("probe")) {
           const std::string& bytes = req.get_file_value("probe").content;
           auto stored = state.probes->put(std::span(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()),
                                           state.options.limits);
           if (!stored.ok()) return send_problem(res, problem_from_input_error(stored.error(), "part \"probe\""));
           request["probe"] = stored->record->id;
         }
         if (req.has_file("scene")) {
           const auto& file = req.get_file_value("scene");
           const bool glb = file.content.rfind("glTF", 0) == 0;
           std::string name = file.filename;
           const auto ext = std::filesystem::path(name).extension().string();
           if (ext != ".gltf" && ext != ".glb") name = glb ? "scene.glb" : "scene.gltf";
           auto parts = multipart_scene_parts(req, {"scene", "probe", "request"});
           if (!parts.ok()) return send_problem(res, problem(400, parts.error().message));
           parts->push_back({name, file.content});
           auto stored = state.scenes->put(*parts, state.options.limits);
           if (!stored.ok()) return send_problem(res, problem_from_input_error(stored.error(), "part \"scene\""));
           request["scene"] = stored->record->id;
         }
         admit_and_render(state, request.dump(), req, res, ctx);
       }},
  };
}

}  // namespace pem::server
