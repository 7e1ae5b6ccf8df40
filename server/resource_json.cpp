#include "resource_json.hpp"

namespace pem::server {

nlohmann::json probe_json(const ProbeRecord& r) {
  return {{"id", r.id},     {"width", r.width}, {"height", r.height}, {"peak", r.peak},
          {"mean", r.mean}, {"energy", r.energy}, {"notes", r.notes}};
}

nlohmann::json scene_json(const SceneRecord& r) {
  nlohmann::json j = {{"id", r.id},
                      {"triangles", r.triangles},
                      {"materials", r.materials},
                      {"bounds", {{"min", r.bounds_min}, {"max", r.bounds_max}}},
                      {"extensions_used", r.extensions_used},
                      {"warnings", r.warnings}};
  if (r.view) j["view"] = camera_json(*r.view);
  return j;
}

nlohmann::json camera_json(const Camera& c) {
  auto vec = [](const glm::dvec3& v) { return nlohmann::json::array({v.x, v.y, v.z}); };
  return {{"position", vec(c.position)}, {"target", vec(c.target)}, {"up", vec(c.up)}, {"yfov_deg", c.yfov_deg}};
}

}  // namespace pem::server
