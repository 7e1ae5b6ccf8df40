#include "session_scenes.hpp"

#include <algorithm>
#include <utility>

#include "file_key.hpp"
#include "scene_inputs.hpp"

namespace pem::api {
namespace {

// The overrides of spec/conventions.md act on the materials before upload: a mirror is
// white, Lambert keeps the base colour; both ignore alpha.
void apply_override(Scene& scene, MaterialOverride override) {
  if (override != MaterialOverride::Mirror) return;
  for (Material& m : scene.materials) m.base_color_factor = glm::vec4(1.0f);
  std::fill(scene.colors.begin(), scene.colors.end(), glm::vec4(1.0f));
}

size_t mesh_bytes(const GpuMesh& m) {
  size_t bytes = 0;
  for (const gpu::Buffer* b : {&m.positions, &m.normals, &m.colors, &m.tangents, &m.uv0, &m.uv1, &m.indices})
    bytes += size_t(b->size());
  for (const gpu::Buffer* b : m.material_buffers()) bytes += size_t(b->size());
  return bytes;
}

}  // namespace

std::string scene_cache_key(const std::string& scene, MaterialOverride override) {
  return "scene/override=" + std::to_string(int(override)) + "/" + file_key(scene);
}

Expected<std::shared_ptr<const DeviceScene>> session_scene(RenderSession& session, const std::string& scene,
                                                           MaterialOverride override) {
  return session.scenes().get_or_build(scene_cache_key(scene, override),
                                       [&]() -> Expected<std::pair<std::shared_ptr<const DeviceScene>, size_t>> {
    auto loaded = std::make_shared<DeviceScene>();
    PEM_TRY(imported, load_scene(scene));
    loaded->scene = std::move(imported);
    apply_override(loaded->scene, override);
    if (loaded->scene.triangle_count() > 0) {
      PEM_TRY(mesh, upload_mesh(session.gpu(), loaded->scene));
      loaded->mesh = std::move(mesh);
    }
    const size_t bytes = mesh_bytes(loaded->mesh) + loaded->scene.vertex_count() * 64 + loaded->scene.indices.size() * 4;
    return std::pair<std::shared_ptr<const DeviceScene>, size_t>(std::move(loaded), bytes);
  });
}

}  // namespace pem::api
