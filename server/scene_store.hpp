#pragma once
// Scenes clients uploaded, by content id (the hash of every part's name and bytes). A scene
// is a .glb, a self-contained .gltf, or a .gltf with the files it names, each part named by
// the URI the glTF uses. The parts are written to a folder of their own, which holds
// nothing else, so the importer's URI rules (no `..`, no absolute paths or schemes) confine
// every read to what the client sent: the service never reads its own files for a client.
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/expected.hpp"
#include "frame/camera.hpp"
#include "record_index.hpp"
#include "service_options.hpp"

namespace pem::server {

struct ScenePart {
  std::string name;  // the URI the glTF uses for it; the main file's name ends .gltf or .glb
  std::string bytes;
};

struct SceneRecord {
  std::string id;
  uint64_t triangles = 0;
  uint64_t materials = 0;
  std::array<double, 3> bounds_min{}, bounds_max{};
  std::vector<std::string> extensions_used;
  std::vector<std::string> warnings;
  std::filesystem::path file;  // the main .gltf/.glb in the scene's folder
  // The camera a request without one renders from (the scene's own, else the automatic
  // view), where a page starts orbiting; absent in records from before it was kept.
  std::optional<Camera> view;
};

struct StoredScene {
  std::shared_ptr<const SceneRecord> record;
  bool created = false;
};

class SceneStore {
 public:
  static Expected<std::unique_ptr<SceneStore>> open(const std::filesystem::path& folder);

  // InvalidArgument naming the part for a bad part name or no/two main files; the
  // importer's error (InvalidArgument, Unsupported, NotFound for a part the glTF names but
  // the upload lacks, LimitExceeded) for a scene that cannot be used.
  Expected<StoredScene> put(const std::vector<ScenePart>& parts, const ServiceLimits& limits);
  std::shared_ptr<const SceneRecord> find(const std::string& id) const;
  size_t count() const { return records_.size(); }  // the uploads it holds
  bool remove(const std::string& id);

 private:
  explicit SceneStore(std::filesystem::path folder) : folder_(std::move(folder)) {}
  std::filesystem::path folder_;
  RecordIndex<SceneRecord> records_;
};

}  // namespace pem::server
