#include "scene/gltf_import.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <set>
#include <sstream>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <tiny_gltf.h>

#include "scene/gltf_materials.hpp"
#include "scene/gltf_mesh.hpp"
#include "scene/gltf_preflight.hpp"
#include "scene/uri_policy.hpp"

namespace pem {
namespace {

Error invalid(const std::string& message) { return make_error(ErrorCode::InvalidArgument, message); }

// tinygltf reaches the file system only through these: reads stay inside the glTF file's
// folder (the preflight already refused URIs that leave it; this holds even if tinygltf
// resolves a path differently, e.g. its fallback to the working directory).
struct FsGuard {
  std::filesystem::path folder;  // empty: nothing may be read
  uint64_t max_file_bytes = 0;
};

bool allowed(const std::string& path, const FsGuard& guard) {
  if (guard.folder.empty()) return false;
  std::error_code ec;
  const std::filesystem::path absolute = std::filesystem::absolute(path, ec);
  return !ec && is_inside_folder(absolute, guard.folder);
}

bool guarded_exists(const std::string& path, void* user) {
  std::error_code ec;
  return allowed(path, *static_cast<FsGuard*>(user)) && std::filesystem::is_regular_file(path, ec);
}

std::string unexpanded(const std::string& path, void*) { return path; }  // no ~ or $VAR expansion

bool guarded_read(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
  const FsGuard& guard = *static_cast<FsGuard*>(user);
  if (!allowed(path, guard)) {
    if (err) *err += "refused to read outside the glTF file's folder: " + path + "\n";
    return false;
  }
  std::error_code ec;
  const uint64_t size = std::filesystem::file_size(path, ec);
  if (ec || size > guard.max_file_bytes) {
    if (err) *err += ec ? "cannot stat " + path + "\n" : path + " is larger than max_file_bytes\n";
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  out->resize(size);
  if (!in || !in.read(reinterpret_cast<char*>(out->data()), std::streamsize(size))) {
    if (err) *err += "cannot read " + path + "\n";
    return false;
  }
  return true;
}

bool refuse_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "writing is disabled\n";
  return false;
}

// Images are kept encoded and decoded later, only when a rendered material uses them and
// within the pixel budget. Bytes from a bufferView are read from the buffer itself then.
bool keep_encoded(tinygltf::Image* image, const int, std::string*, std::string*, int, int, const unsigned char* bytes,
                  int size, void*) {
  if (image->bufferView < 0 && size > 0) image->image.assign(bytes, bytes + size);
  return true;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  return lines;
}

std::string joined_lines(const std::string& text) {
  std::string out;
  for (const std::string& line : lines_of(text)) out += (out.empty() ? "" : "; ") + line;
  return out.empty() ? "tinygltf could not load it" : out;
}

Expected<tinygltf::Model> load_model(const GltfFile& file, FsGuard guard, std::vector<std::string>& warnings) {
  if (file.bytes.size() > std::numeric_limits<unsigned int>::max())
    return make_error(ErrorCode::LimitExceeded, "files of 4 GiB or more cannot be read");
  tinygltf::TinyGLTF loader;
  loader.SetFsCallbacks(tinygltf::FsCallbacks{guarded_exists, unexpanded, guarded_read, refuse_write, &guard});
  loader.SetImageLoader(keep_encoded, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  bool loaded = false;
  const auto size = static_cast<unsigned int>(file.bytes.size());
  const std::string folder = file.folder.string();
  try {
    loaded = file.binary
                 ? loader.LoadBinaryFromMemory(&model, &err, &warn, file.bytes.data(), size, folder)
                 : loader.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(file.bytes.data()),
                                              size, folder);
  } catch (const std::exception& e) {  // tinygltf and its JSON parser may throw on hostile input
    err += e.what();
    loaded = false;
  }
  if (!loaded) return invalid(joined_lines(err));
  for (std::string& line : lines_of(warn)) warnings.push_back("tinygltf: " + line);
  return model;
}

Expected<glm::dmat4> local_transform(const tinygltf::Node& node, int index) {
  const std::string where = "node " + std::to_string(index);
  glm::dmat4 m(1.0);
  if (node.matrix.size() == 16) {
    m = glm::make_mat4(node.matrix.data());  // column-major, as glm
  } else if (!node.matrix.empty()) {
    return invalid(where + ": matrix has " + std::to_string(node.matrix.size()) + " values, not 16");
  } else {
    if (!node.translation.empty() && node.translation.size() != 3) return invalid(where + ": translation is not 3 values");
    if (!node.rotation.empty() && node.rotation.size() != 4) return invalid(where + ": rotation is not 4 values");
    if (!node.scale.empty() && node.scale.size() != 3) return invalid(where + ": scale is not 3 values");
    if (node.translation.size() == 3)
      m = glm::translate(m, glm::dvec3(node.translation[0], node.translation[1], node.translation[2]));
    if (node.rotation.size() == 4) {
      // glTF stores (x, y, z, w); glm's constructor takes w first.
      glm::dquat q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
      const double length = glm::length(q);
      if (!(length > 0.0) || !std::isfinite(length)) return invalid(where + ": rotation is not a usable quaternion");
      m = m * glm::mat4_cast(q / length);
    }
    if (node.scale.size() == 3) m = glm::scale(m, glm::dvec3(node.scale[0], node.scale[1], node.scale[2]));
  }
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(m[c][r])) return invalid(where + ": transform is not finite");
  return m;
}

Expected<std::vector<int>> root_nodes(const tinygltf::Model& model) {
  if (model.defaultScene >= 0) {
    if (size_t(model.defaultScene) >= model.scenes.size())
      return invalid("scene " + std::to_string(model.defaultScene) + " does not exist");
    return model.scenes[size_t(model.defaultScene)].nodes;
  }
  if (!model.scenes.empty()) return model.scenes[0].nodes;
  std::vector<bool> is_child(model.nodes.size(), false);
  for (const tinygltf::Node& node : model.nodes)
    for (const int child : node.children)
      if (child >= 0 && size_t(child) < model.nodes.size()) is_child[size_t(child)] = true;
  std::vector<int> roots;
  for (size_t i = 0; i < model.nodes.size(); ++i)
    if (!is_child[i]) roots.push_back(int(i));
  return roots;
}

struct MeshInstance {
  int mesh = -1;
  glm::dmat4 world{1.0};
};

std::optional<SceneCamera> camera_at(const glm::dmat4& world, const tinygltf::Camera& camera) {
  const double yfov = camera.perspective.yfov;
  const glm::dvec3 forward(world * glm::dvec4(0.0, 0.0, -1.0, 0.0));  // glTF cameras look down -Z, +Y up
  const glm::dvec3 up(world * glm::dvec4(0.0, 1.0, 0.0, 0.0));
  const double f = glm::length(forward), u = glm::length(up);
  if (!(yfov > 0.0 && yfov < std::numbers::pi) || !(f > 0.0) || !(u > 0.0) || !std::isfinite(f) || !std::isfinite(u))
    return std::nullopt;
  const glm::dvec3 position(world[3]);
  return SceneCamera{position, position + forward / f, up / u, yfov * 180.0 / std::numbers::pi};
}

// Depth-first, parents before children, in file order; glTF node hierarchies are disjoint
// trees, so a node reached twice (a cycle or two parents) is refused rather than
// instanced again (which could otherwise grow exponentially).
Expected<std::vector<MeshInstance>> walk_nodes(const tinygltf::Model& model, Scene& scene) {
  PEM_TRY(roots, root_nodes(model));
  std::vector<MeshInstance> instances;
  std::vector<bool> visited(model.nodes.size(), false);
  std::vector<std::pair<int, glm::dmat4>> stack;
  for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.emplace_back(*it, glm::dmat4(1.0));
  while (!stack.empty()) {
    const auto [index, parent] = stack.back();
    stack.pop_back();
    if (index < 0 || size_t(index) >= model.nodes.size()) return invalid("node " + std::to_string(index) + " does not exist");
    if (visited[size_t(index)])
      return invalid("node " + std::to_string(index) + " is reached twice (node hierarchies must be disjoint trees)");
    visited[size_t(index)] = true;
    const tinygltf::Node& node = model.nodes[size_t(index)];
    PEM_TRY(local, local_transform(node, index));
    const glm::dmat4 world = parent * local;
    if (node.mesh >= 0) {
      if (size_t(node.mesh) >= model.meshes.size())
        return invalid("node " + std::to_string(index) + ": mesh " + std::to_string(node.mesh) + " does not exist");
      instances.push_back({node.mesh, world});
      if (node.skin >= 0)
        scene.warnings.push_back("node " + std::to_string(index) + ": skin ignored; the bind pose is rendered");
    }
    if (node.camera >= 0) {
      if (size_t(node.camera) >= model.cameras.size())
        return invalid("node " + std::to_string(index) + ": camera " + std::to_string(node.camera) + " does not exist");
      const tinygltf::Camera& camera = model.cameras[size_t(node.camera)];
      if (camera.type != "perspective")
        scene.warnings.push_back("camera " + std::to_string(node.camera) + " is " + camera.type + "; ignored");
      else if (!scene.camera && !(scene.camera = camera_at(world, camera)))
        scene.warnings.push_back("camera " + std::to_string(node.camera) + " is degenerate; ignored");
    }
    for (auto child = node.children.rbegin(); child != node.children.rend(); ++child) stack.emplace_back(*child, world);
  }
  return instances;
}

std::string primitive_label(const tinygltf::Model& model, int mesh, size_t primitive) {
  const std::string& name = model.meshes[size_t(mesh)].name;
  return "mesh " + (name.empty() ? "" : "'" + name + "' ") + "(" + std::to_string(mesh) + ") primitive " +
         std::to_string(primitive);
}

Status check_limits(const tinygltf::Model& model, const std::vector<MeshInstance>& instances,
                    const SceneLimits& limits) {
  uint64_t triangles = 0, vertices = 0;
  for (const MeshInstance& instance : instances) {
    const auto& primitives = model.meshes[size_t(instance.mesh)].primitives;
    for (size_t p = 0; p < primitives.size(); ++p) {
      auto size = primitive_size(model, primitives[p]);
      if (!size) return invalid(primitive_label(model, instance.mesh, p) + ": " + size.error().message);
      triangles += size->triangles;
      vertices += size->vertices;
    }
    // Stop early: a hostile file could otherwise overflow the sums.
    if (triangles > limits.max_triangles)
      return make_error(ErrorCode::LimitExceeded, "the scene has more than max_triangles = " +
                                                      std::to_string(limits.max_triangles) + " triangles");
    if (vertices > 3 * limits.max_triangles || vertices > std::numeric_limits<uint32_t>::max())
      return make_error(ErrorCode::LimitExceeded,
                        "the scene has " + std::to_string(vertices) + " or more vertices, more than 3 × max_triangles = " +
                            std::to_string(3 * limits.max_triangles) + " (or 2^32)");
  }
  return ok_status();
}

void warn_unsupported_extensions(const tinygltf::Model& model, Scene& scene) {
  for (const std::string& name : model.extensionsUsed)
    if (!is_supported_required_extension(name) &&
        std::find(model.extensionsRequired.begin(), model.extensionsRequired.end(), name) ==
            model.extensionsRequired.end())
      scene.warnings.push_back("extension " + name + " is used but not supported; ignored");
  if (!model.animations.empty()) scene.warnings.push_back("animations ignored; the file's pose is rendered");
}

// Instanced meshes repeat the same warning; keep the first of each.
void dedupe(std::vector<std::string>& warnings) {
  std::set<std::string> seen;
  std::erase_if(warnings, [&](const std::string& w) { return !seen.insert(w).second; });
}

Expected<Scene> build_scene(const tinygltf::Model& model, const SceneLimits& limits, Scene scene) {
  warn_unsupported_extensions(model, scene);
  PEM_TRY(instances, walk_nodes(model, scene));
  PEM_CHECK(check_limits(model, instances, limits));

  MaterialTable materials(model, scene, limits.max_texture_pixels);
  AccessorCache cache(model);
  for (const MeshInstance& instance : instances) {
    const auto& primitives = model.meshes[size_t(instance.mesh)].primitives;
    for (size_t p = 0; p < primitives.size(); ++p) {
      PrimitiveInstance item{&primitives[p], instance.world, 0, primitive_label(model, instance.mesh, p)};
      PEM_TRY(size, primitive_size(model, primitives[p]));
      if (size.triangles > 0) {
        auto material = materials.material(primitives[p].material);
        if (!material) return make_error(material.error().code, item.where + ": " + material.error().message);
        item.material = *material;
      }
      PEM_CHECK(append_primitive(model, item, cache, scene));
    }
  }
  scene.bounds = triangle_bounds(scene);
  dedupe(scene.warnings);
  return scene;
}

Expected<Scene> import_file(const GltfFile& file, const SceneLimits& limits) {
  Scene scene;
  // Checked before tinygltf sees the bytes, malformed or not: it copies chunks by their
  // declared lengths.
  if (file.binary) PEM_CHECK(check_glb_container(file.bytes));
  const std::optional<nlohmann::json> document = gltf_json(file);
  if (!document) {
    // Malformed: tinygltf says how, with nothing on disk open to it.
    auto failed = load_model(file, FsGuard{}, scene.warnings);
    return failed ? invalid("malformed glTF") : failed.error();
  }
  PEM_CHECK(preflight_gltf(*document, file.folder, limits.max_file_bytes));
  PEM_TRY(model, load_model(file, FsGuard{file.folder, limits.max_file_bytes}, scene.warnings));
  return build_scene(model, limits, std::move(scene));
}

}  // namespace

Expected<Scene> import_gltf(const std::filesystem::path& file, const SceneLimits& limits) {
  PEM_TRY(source, read_gltf_file(file, limits.max_file_bytes));  // its errors name the path
  auto scene = import_file(source, limits);
  if (!scene) return make_error(scene.error().code, file.filename().string() + ": " + scene.error().message);
  return scene;
}

}  // namespace pem
