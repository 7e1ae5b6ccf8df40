#include <httplib.h>

#include "problem.hpp"
#include "resource_json.hpp"
#include "routes.hpp"

namespace pem::server {
namespace {

bool starts_with(const std::string& s, std::string_view prefix) { return s.rfind(prefix, 0) == 0; }

// A single-file body: the GLB container by its magic, else glTF JSON.
ScenePart single_file(const std::string& body) {
  return {starts_with(body, "glTF") ? "scene.glb" : "scene.gltf", body};
}

}  // namespace

// The scene parts of a multipart body: each part named by the URI the glTF uses (its field
// name, else its file name); `skip` names fields that are not scene files.
Expected<std::vector<ScenePart>> multipart_scene_parts(const httplib::Request& req,
                                                       const std::vector<std::string>& skip) {
  std::vector<ScenePart> parts;
  for (const auto& [field, file] : req.files) {
    if (std::find(skip.begin(), skip.end(), field) != skip.end()) continue;
    const std::string name = field.empty() ? file.filename : field;
    if (name.empty()) return make_error(ErrorCode::InvalidArgument, "a multipart part has neither a name nor a file name");
    parts.push_back({name, file.content});
  }
  return parts;
}

std::vector<Route> scene_routes(ServiceState& state) {
  return {
      {"POST", "/v1/scenes", "POST /v1/scenes",
       [&state](const httplib::Request& req, httplib::Response& res, RequestContext& ctx) {
         const std::string type = media_type(req);
         std::vector<ScenePart> parts;
         if (type == "multipart/form-data") {
           auto found = multipart_scene_parts(req, {});
           if (!found.ok()) return send_problem(res, problem(400, found.error().message));
           parts = std::move(*found);
         } else if (type == "model/gltf-binary" || type == "model/gltf+json" || type == "application/octet-stream" ||
                    type == "application/json") {
           if (req.body.empty()) return send_problem(res, problem(400, "the body is empty: send a .glb or .gltf"));
           parts.push_back(single_file(req.body));
         } else {
           return send_problem(res, problem(415, "a scene is sent as model/gltf-binary, model/gltf+json or "
                                                 "multipart/form-data, not \"" + type + "\""));
         }
         auto stored = state.scenes->put(parts, state.options.limits);
         if (!stored.ok()) return send_problem(res, problem_from_input_error(stored.error(), "scene"));
         ctx.log["scene"] = stored->record->id;
         res.set_header("Location", "/v1/scenes/" + stored->record->id);
         send_json(res, stored->created ? 201 : 200, scene_json(*stored->record));
       }},
      {"GET", R"(/v1/scenes/([^/]+))", "GET /v1/scenes/{id}",
       [&state](const httplib::Request& req, httplib::Response& res, RequestContext&) {
         const auto record = state.find_scene(req.matches[1]);
         if (!record) return send_problem(res, problem(404, "no scene with id \"" + std::string(req.matches[1]) + "\""));
         send_json(res, 200, scene_json(*record));
       }},
      {"DELETE", R"(/v1/scenes/([^/]+))", "DELETE /v1/scenes/{id}",
       [&state](const httplib::Request& req, httplib::Response& res, RequestContext&) {
         const std::string id = req.matches[1];
         if (id == "default") return send_problem(res, problem(405, "the built-in scene cannot be deleted"));
         if (!state.scenes->remove(id)) return send_problem(res, problem(404, "no scene with id \"" + id + "\""));
         res.status = 204;
       }},
  };
}

}  // namespace pem::server
