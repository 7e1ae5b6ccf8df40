#include <httplib.h>

#include <fstream>
#include <set>
#include <sstream>

#include "batch_jobs.hpp"
#include "batch_manifest.hpp"
#include "routes.hpp"
#include "zip_archive.hpp"

namespace pem::server {
namespace {


// Names inside the zip: relative, '/'-separated, no '..', a .png or .exr file.
bool valid_output(const std::string& name) {
  if (name.empty() || name.size() > 200 || name.front() == '/') return false;
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-' || c == '/')) return false;
  std::string part;
  std::istringstream parts(name + "/");
  while (std::getline(parts, part, '/'))
    if (part.empty() || part == "." || part == ".." || part.front() == '.') return false;
  const std::string ext = name.size() > 4 ? name.substr(name.size() - 4) : "";
  return ext == ".png" || ext == ".exr";
}

// Each entry's `output` checked and its request admitted; a refused request fails its
// item alone. nullopt with a problem sent when the manifest itself is bad.
std::optional<std::vector<BatchJobItem>> admitted_items(ServiceState& state,
                                                        const std::vector<api::ManifestEntry>& entries, size_t limit,
                                                        httplib::Response& res) {
  if (entries.empty()) {
    send_problem(res, problem(400, "the manifest holds no render requests"));
    return std::nullopt;
  }
  if (entries.size() > limit) {
    send_problem(res, problem(413, std::to_string(entries.size()) + " renders are more than the limit of " +
                                       std::to_string(limit) + " per batch"));
    return std::nullopt;
  }
  std::vector<BatchJobItem> items;
  std::set<std::string> outputs;
  for (const auto& entry : entries) {
    const std::string& at = entry.label;
    if (!entry.item.is_object()) {
      send_problem(res, problem(400, at + ": each render is a JSON object"));
      return std::nullopt;
    }
    auto output = api::batch_output_field(entry.item);
    if (!output.ok()) {
      send_problem(res, problem(400, at + ": " + output.error().message, "output"));
      return std::nullopt;
    }
    BatchJobItem item;
    item.output = output->path.string();
    if (!valid_output(item.output)) {
      send_problem(res, problem(400, at + ": output \"" + item.output + "\" must be a relative path of letters, "
                                     "digits, '.', '_', '-' and '/' ending in .png or .exr", "output"));
      return std::nullopt;
    }
    if (!outputs.insert(item.output).second) {
      send_problem(res, problem(400, at + ": output \"" + item.output + "\" is named twice", "output"));
      return std::nullopt;
    }
    nlohmann::json request = entry.item;
    request["output"] = output->options;  // with the extension's format, so Accept plays no part
    Admission admission = admit_render(state, request.dump(), "");
    if (admission.refusal) {
      item.state = BatchJobItemState::Failed;
      item.error = admission.refusal->detail;
    } else {
      item.admitted = std::move(*admission.render);
    }
    items.push_back(std::move(item));
  }
  return items;
}

std::shared_ptr<BatchJob> found_job(ServiceState& state, const httplib::Request& req, httplib::Response& res) {
  auto job = state.batches->find(req.matches[1]);
  if (!job) send_problem(res, problem(404, "no batch with id \"" + std::string(req.matches[1]) + "\""));
  return job;
}

}  // namespace

std::vector<Route> batch_routes(ServiceState& state) {
  return {
      {"POST", "/v1/batch", "POST /v1/batch",
       [&state](const httplib::Request& req, httplib::Response& res, RequestContext& ctx) {
         const std::string type = media_type(req);
         if (type != "application/json" && type != "application/x-ndjson" && type != "application/jsonl")
           return send_problem(res, problem(415, "a batch is a JSON list of render requests (application/json) or "
                                                 "JSON Lines (application/x-ndjson)"));
         auto entries = api::manifest_entries(req.body);
         if (!entries.ok()) return send_problem(res, problem(400, entries.error().message));
         auto items = admitted_items(state, *entries, state.batches->limits().items, res);
         if (!items) return;
         auto job = state.batches->submit(std::move(*items));
         if (!job.ok()) {
           if (job.error().code == ErrorCode::LimitExceeded) {
             res.set_header("Retry-After", "5");
             return send_problem(res, problem(429, job.error().message));
           }
           return send_problem(res, problem_from_error(job.error()));
         }
         ctx.log["batch"] = (*job)->id;
         res.set_header("Location", "/v1/batch/" + (*job)->id);
         send_json(res, 202, batch_json(**job));
       }},
      {"GET", R"(/v1/batch/([0-9a-f]{32}))", "GET /v1/batch/{id}",
       [&state](const httplib::Request& req, httplib::Response& res, RequestContext&) {
         if (auto job = found_job(state, req, res)) send_json(res, 200, batch_json(*job));
       }},
      {"GET", R"(/v1/batch/([0-9a-f]{32})/outputs\.zip)", "GET /v1/batch/{id}/outputs.zip",
       [&state](const httplib::Request& req, httplib::Response& res, RequestContext&) {
         auto job = found_job(state, req, res);
         if (!job) return;
         std::vector<ZipEntry> entries;
         {
           std::lock_guard lock(job->mutex);
           if (job->state == BatchState::Queued || job->state == BatchState::Running)
             return send_problem(res, problem(409, "the batch is still " + std::string(to_string(job->state)) +
                                                       "; its outputs are ready when GET /v1/batch/" + job->id +
                                                       " says \"done\""));
           for (const auto& item : job->items) {
             if (item.state != BatchJobItemState::Done) continue;
             std::ifstream in(job->folder / item.output, std::ios::binary);
             entries.push_back({item.output, std::string(std::istreambuf_iterator<char>(in), {})});
           }
         }
         auto zip = zip_stored(entries);
         if (!zip.ok()) return send_problem(res, problem_from_error(zip.error()));
         res.status = 200;
         res.set_header("Content-Disposition", "attachment; filename=\"batch-" + job->id + ".zip\"");
         res.set_content(std::move(*zip), "application/zip");
       }},
      {"DELETE", R"(/v1/batch/([0-9a-f]{32}))", "DELETE /v1/batch/{id}",
       [&state](const httplib::Request& req, httplib::Response& res, RequestContext&) {
         if (!state.batches->remove(req.matches[1]))
           return send_problem(res, problem(404, "no batch with id \"" + std::string(req.matches[1]) + "\""));
         res.status = 204;
       }},
  };
}

}  // namespace pem::server
