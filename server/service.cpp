#include "service.hpp"

#include <chrono>
#include <cstdint>
#include <thread>
#include <cstdlib>

#include <sys/socket.h>

#include <httplib.h>

#include "core/fault_injection.hpp"
#include "session_probes.hpp"
#include "problem.hpp"
#include "batch_jobs.hpp"
#include "routes.hpp"
#include "scene/default_scene.hpp"
#include "scene_inputs.hpp"
#include "service_state.hpp"

namespace pem::server {
namespace {

Expected<std::shared_ptr<const ProbeRecord>> default_probe_record() {
  PEM_TRY(sky, api::read_loaded_probe("default"));
  auto r = make_probe_record("default", sky, "default");
  return std::shared_ptr<const ProbeRecord>(std::move(r));
}

std::shared_ptr<const SceneRecord> default_scene_record() {
  const Scene scene = make_default_scene();
  auto r = std::make_shared<SceneRecord>();
  r->id = "default";
  r->triangles = scene.triangle_count();
  r->materials = scene.materials.size();
  for (int i = 0; i < 3; ++i) {
    r->bounds_min[size_t(i)] = scene.bounds.min[i];
    r->bounds_max[size_t(i)] = scene.bounds.max[i];
  }
  r->warnings = scene.warnings;
  r->view = api::view_camera(std::nullopt, scene);
  r->file = "default";
  return r;
}

Expected<std::filesystem::path> make_temporary_folder() {
  std::string pattern = (std::filesystem::temp_directory_path() / "pemrender-uploads-XXXXXX").string();
  if (!::mkdtemp(pattern.data())) return make_error(ErrorCode::Io, "cannot create a temporary folder for uploads");
  return std::filesystem::path(pattern);
}

// Content-Length as a number; an unparsable one counts as too large.
uint64_t content_length(const httplib::Request& req) {
  const std::string text = req.get_header_value("Content-Length");
  if (text.empty()) return 0;
  if (text.find_first_not_of("0123456789") != std::string::npos || text.size() > 19) return UINT64_MAX;
  return std::stoull(text);
}

void configure_http(httplib::Server& http, ServiceState& state) {
  const ServiceOptions& o = state.options;
  http.new_task_queue = [threads = o.http_threads] { return new httplib::ThreadPool(threads); };
  http.set_payload_max_length(o.limits.body_bytes);
  http.set_read_timeout(std::chrono::seconds(30));
  http.set_write_timeout(std::chrono::seconds(30));
  http.set_keep_alive_max_count(100);
  http.set_keep_alive_timeout(5);
  // httplib's default options add SO_REUSEPORT, which would let a second service bind the
  // same port and silently take half its connections.
  http.set_socket_options([](socket_t sock) {
    int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  // Bodies are judged by their headers before a byte of them is read: httplib applies its
  // payload limit to Content-Length bodies only, so chunked ones are refused (411).
  http.set_pre_routing_handler([&state](const httplib::Request& req, httplib::Response& res) {
    // The body stays unread, so the connection cannot carry another request.
    if (req.has_header("Transfer-Encoding")) {
      res.set_header("Connection", "close");
      send_problem(res, problem(411, "send the body with a Content-Length (chunked request bodies are not taken)"));
      state.metrics.count_request("unrouted", res.status, 0.0);
      return httplib::Server::HandlerResponse::Handled;
    }
    const uint64_t length = content_length(req);
    if (length > state.options.limits.body_bytes) {
      res.set_header("Connection", "close");
      send_problem(res, problem(413, "the body's " + std::to_string(length) + " bytes are more than the limit of " +
                                         std::to_string(state.options.limits.body_bytes)));
      state.metrics.count_request("unrouted", res.status, 0.0);
      return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  // Statuses httplib answers itself (no route, body over the limit, unparsable request)
  // get a problem body too.
  http.set_error_handler(httplib::Server::HandlerWithResponse([&state](const httplib::Request& req,
                                                                     httplib::Response& res) {
    if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
    const std::string detail = res.status == 404   ? "no route " + req.method + " " + req.path
                               : res.status == 413 ? "the body is larger than the limit of " +
                                                         std::to_string(state.options.limits.body_bytes) + " bytes"
                                                   : "the request could not be read";
    send_problem(res, problem(res.status, detail));
    state.metrics.count_request("unrouted", res.status, 0.0);
    return httplib::Server::HandlerResponse::Handled;
  }));
}

}  // namespace

Expected<std::unique_ptr<Service>> Service::create(DeviceOpener open_device, const ServiceOptions& options) {
  std::unique_ptr<Service> service(new Service());
  auto state = std::make_unique<ServiceState>();
  state->options = options;

  std::filesystem::path uploads;
  api::SessionOptions session;
  session.probe_bytes = options.budgets.probe_bytes;
  session.lighting_bytes = options.budgets.lighting_bytes;
  session.scene_bytes = options.budgets.scene_bytes;
  session.shadow_bytes = options.budgets.shadow_bytes;
  session.log = [&log = state->log](LogLevel level, std::string_view text) {
    log.event("cache", {{"level", log_level_name(level)}, {"message", std::string(text)}});
  };
  if (options.cache_dir) {
    session.disk_cache = *options.cache_dir / "lighting";
    uploads = *options.cache_dir / "uploads";
  } else {
    PEM_TRY(temporary, make_temporary_folder());
    uploads = temporary;
    service->temporary_uploads_ = temporary;
  }
  PEM_TRY(device, DeviceSlot::open(std::move(open_device), session, state->log));
  state->device = std::move(device);
  PEM_TRY(probes, ProbeStore::open(uploads / "probes"));
  state->probes = std::move(probes);
  PEM_TRY(scenes, SceneStore::open(uploads / "scenes"));
  state->scenes = std::move(scenes);
  state->queue = std::make_unique<RenderQueue>(options.queue_length, options.concurrent_renders);
  state->results = std::make_unique<LruCache<EncodedRender>>(options.budgets.result_bytes);
  if (options.token_file) {
    PEM_TRY(auth, BearerAuth::from_file(*options.token_file));
    state->auth = std::move(auth);
  }
  PEM_TRY(batches, BatchJobs::open(*state, uploads / "batches"));
  state->batches = std::move(batches);
  PEM_TRY(default_probe, default_probe_record());
  state->default_probe = std::move(default_probe);
  state->default_scene = default_scene_record();

  service->http_ = std::make_unique<httplib::Server>();
  configure_http(*service->http_, *state);
  for (auto routes : {health_routes(*state), probe_routes(*state), scene_routes(*state), render_routes(*state),
                      batch_routes(*state), diff_routes(*state), status_routes(*state), page_routes(*state)}) {
    add_routes(*service->http_, *state, routes);
    for (const Route& r : routes) service->route_names_.push_back(r.name);
  }
  service->state_ = std::move(state);
  return service;
}

Service::~Service() {
  // The batch worker waits on queued renders: it stops before the queue drains.
  if (state_) state_->batches.reset();
  if (state_) state_->queue->drain();
  if (!temporary_uploads_.empty()) {
    std::error_code ec;
    std::filesystem::remove_all(temporary_uploads_, ec);
  }
}

Expected<int> Service::bind() {
  const ServiceOptions& o = state_->options;
  const int port = o.port == 0 ? http_->bind_to_any_port(o.host) : (http_->bind_to_port(o.host, o.port) ? o.port : -1);
  if (port < 0)
    return make_error(ErrorCode::Io, "cannot listen on " + o.host + ":" + std::to_string(o.port) +
                                         " (in use, or not an address of this machine)");
  return port;
}

Status Service::serve() {
  serving_ = true;
  if (state_->draining) {
    served_ = true;
    return ok_status();
  }
  nlohmann::json fields{{"device", device_name()},
                        {"concurrent_renders", state_->options.concurrent_renders},
                        {"queue_length", state_->options.queue_length}};
  // Loud, so that a fault left armed outside a test is seen.
  if (const std::string fault = armed_fault(); !fault.empty()) fields["fault_injected"] = fault;
  state_->log.event("listening", std::move(fields));
  const bool clean = http_->listen_after_bind();
  served_ = true;
  state_->queue->drain();
  state_->log.event("stopped");
  if (!clean && !state_->draining) return make_error(ErrorCode::Io, "the listening socket failed");
  return ok_status();
}

std::string Service::device_name() const { return state_->device->info().name; }

void Service::stop() {
  if (state_->draining.exchange(true)) return;
  state_->log.event("draining", {{"queued", state_->queue->depth()}, {"running", state_->queue->running()}});
  if (!serving_) return;
  while (!http_->is_running() && !served_) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  http_->stop();
}

}  // namespace pem::server
