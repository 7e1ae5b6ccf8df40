#pragma once
// The JSON a client sees for an uploaded probe or scene (api/openapi.yaml: Probe, Scene).
#include <nlohmann/json.hpp>

#include "probe_store.hpp"
#include "scene_store.hpp"

namespace pem::server {

nlohmann::json probe_json(const ProbeRecord& probe);
nlohmann::json scene_json(const SceneRecord& scene);

}  // namespace pem::server
