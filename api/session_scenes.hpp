#pragma once
// Scenes into a session: imported (material override applied), uploaded, and kept in
// the session's scene cache, so every render and every caller that needs a scene's
// bounds (batches framing a named view) shares one load.
#include <memory>
#include <string>

#include "core/expected.hpp"
#include "render_request.hpp"
#include "render_session.hpp"

namespace pem::api {

// The key of a scene file (or "default") under an override: the file's identity
// (file_key.hpp) and the override, since the override changes the uploaded materials.
std::string scene_cache_key(const std::string& scene, MaterialOverride override);

Expected<std::shared_ptr<const DeviceScene>> session_scene(RenderSession& session, const std::string& scene,
                                                           MaterialOverride override);

}  // namespace pem::api
