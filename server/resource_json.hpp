#pragma once
// The JSON a client sees for an uploaded probe or scene (api/openapi.yaml: Probe, Scene).
#include <nlohmann/json.hpp>

#include "probe_store.hpp"
#include "scene_store.hpp"

namespace pem::server {

nlohmann::json probe_json(const ProbeRecord& probe);
nlohmann::json scene_json(const SceneRecord& scene);
// {position, target, up, yfov_deg}: the request's camera field.
nlohmann::json camera_json(const Camera& camera);

}  // namespace pem::server
