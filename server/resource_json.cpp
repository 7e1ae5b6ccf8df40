#include "resource_json.hpp"

namespace pem::server {

nlohmann::json probe_json(const ProbeRecord& r) {
  return {{"id", r.id},     {"width", r.width}, {"height", r.height}, {"peak", r.peak},
          {"mean", r.mean}, {"energy", r.energy}, {"notes", r.notes}};
}

nlohmann::json scene_json(const SceneRecord& r) {
  return {{"id", r.id},
          {"triangles", r.triangles},
          {"materials", r.materials},
          {"bounds", {{"min", r.bounds_min}, {"max", r.bounds_max}}},
          {"extensions_used", r.extensions_used},
          {"warnings", r.warnings}};
}

}  // namespace pem::server
