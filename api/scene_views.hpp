#pragma once
// The items of a folder of scenes seen from named views (thumbnails): every .gltf and
// .glb directly inside the folder, in name order, from each view in the order given,
// written to the output folder as <scene stem>-<view>.png (or .exr).
#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

#include "batch_manifest.hpp"
#include "named_view.hpp"

namespace pem::api {

struct SceneViews {
  std::filesystem::path scenes;
  std::vector<NamedView> views;
  std::filesystem::path out_dir;
  // What every item shares: a render request without scene or camera (probe, size,
  // quality, output options), relative paths against the working folder.
  nlohmann::json request = nlohmann::json::object();
};

// NotFound for a missing folder; InvalidArgument for a folder without scenes, a bad
// request (naming the item and field), or two scenes of one stem (a.gltf, a.glb).
Expected<std::vector<BatchItem>> scene_view_items(const SceneViews& spec, const RequestLimits& limits = {});

}  // namespace pem::api
