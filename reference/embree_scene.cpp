#include "embree_scene.hpp"

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include <embree3/rtcore.h>
#include <glm/geometric.hpp>

#include "surface.hpp"

namespace pem::reference {
namespace {

// What a filter needs to find a hit's triangle and material.
struct GeometryInfo {
  const Scene* scene = nullptr;
  uint32_t first_triangle = 0;
  uint32_t material = 0;
};

void cut_out_filter(const RTCFilterFunctionNArguments* args) {
  const auto* info = static_cast<const GeometryInfo*>(args->geometryUserPtr);
  const Material& material = info->scene->materials[info->material];
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    const uint32_t triangle = info->first_triangle + RTCHitN_primID(args->hit, args->N, i);
    if (cut_out_at(*info->scene, material, triangle, RTCHitN_u(args->hit, args->N, i), RTCHitN_v(args->hit, args->N, i)))
      args->valid[i] = 0;
  }
}

Error embree_error(RTCDevice device, const std::string& what) {
  const RTCError e = rtcGetDeviceError(device);
  return make_error(e == RTC_ERROR_OUT_OF_MEMORY ? ErrorCode::OutOfMemory : ErrorCode::Internal,
                    "Embree: " + what + " failed (error " + std::to_string(int(e)) + ")");
}

RTCRay make_ray(const glm::dvec3& origin, const Direction& direction, float tnear) {
  RTCRay ray{};
  ray.org_x = float(origin.x);
  ray.org_y = float(origin.y);
  ray.org_z = float(origin.z);
  ray.dir_x = float(direction.x);
  ray.dir_y = float(direction.y);
  ray.dir_z = float(direction.z);
  ray.tnear = tnear;
  ray.tfar = std::numeric_limits<float>::infinity();
  ray.mask = ~0u;
  return ray;
}

}  // namespace

struct EmbreeScene::State {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<float> vertices;  // xyz per vertex and one float of padding: Embree reads 16 bytes at a time
  std::vector<GeometryInfo> geometries;  // by geometry id
  float shadow_tnear = 0.0f;

  ~State() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

Expected<EmbreeScene> EmbreeScene::build(const Scene& scene, bool alpha_cutouts) {
  auto state = std::make_shared<State>();
  state->device = rtcNewDevice(nullptr);
  if (!state->device) return embree_error(nullptr, "creating a device");
  if (rtcGetDeviceProperty(state->device, RTC_DEVICE_PROPERTY_BACKFACE_CULLING_ENABLED) != 0)
    return make_error(ErrorCode::Unsupported, "Embree was built with back-face culling; every face must be hit");
  if (alpha_cutouts && rtcGetDeviceProperty(state->device, RTC_DEVICE_PROPERTY_FILTER_FUNCTION_SUPPORTED) == 0)
    return make_error(ErrorCode::Unsupported, "Embree was built without filter functions; alpha cut-outs need them");
  state->scene = rtcNewScene(state->device);
  if (!state->scene) return embree_error(state->device, "creating a scene");
  // Robust traversal: a ray through a shared edge hits one of its triangles, never neither.
  rtcSetSceneFlags(state->scene, RTC_SCENE_FLAG_ROBUST);

  state->vertices.reserve(scene.positions.size() * 3 + 1);
  for (const glm::vec3& p : scene.positions) state->vertices.insert(state->vertices.end(), {p.x, p.y, p.z});
  state->vertices.push_back(0.0f);
  for (const Primitive& prim : scene.primitives)
    if (prim.index_count >= 3) state->geometries.push_back({&scene, prim.first_index / 3, prim.material});
  size_t g = 0;
  for (const Primitive& prim : scene.primitives) {
    if (prim.index_count < 3) continue;
    RTCGeometry geometry = rtcNewGeometry(state->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    if (!geometry) return embree_error(state->device, "creating a triangle geometry");
    rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, state->vertices.data(), 0,
                               3 * sizeof(float), scene.positions.size());
    rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, scene.indices.data(),
                               size_t(prim.first_index) * sizeof(uint32_t), 3 * sizeof(uint32_t), prim.index_count / 3);
    const AlphaMode mode = scene.materials[prim.material].alpha_mode;
    if (alpha_cutouts && mode != AlphaMode::Opaque) {
      rtcSetGeometryUserData(geometry, &state->geometries[g]);
      rtcSetGeometryIntersectFilterFunction(geometry, cut_out_filter);
      rtcSetGeometryOccludedFilterFunction(geometry, cut_out_filter);
    }
    rtcCommitGeometry(geometry);
    rtcAttachGeometryByID(state->scene, geometry, unsigned(g));
    rtcReleaseGeometry(geometry);
    ++g;
  }
  rtcCommitScene(state->scene);
  if (rtcGetDeviceError(state->device) != RTC_ERROR_NONE) return embree_error(state->device, "building the scene");

  const Bounds b = triangle_bounds(scene);
  if (!b.empty()) {
    const float extent = std::max({glm::length(b.max - b.min), glm::length(b.min), glm::length(b.max)});
    state->shadow_tnear = 1e-5f * extent;
  }
  EmbreeScene out;
  out.state_ = std::move(state);
  return out;
}

std::optional<RayHit> EmbreeScene::intersect(const glm::dvec3& origin, const Direction& direction) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit query{};
  query.ray = make_ray(origin, direction, 0.0f);
  query.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  query.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(state_->scene, &context, &query);
  if (query.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  const GeometryInfo& info = state_->geometries[query.hit.geomID];
  return RayHit{info.first_triangle + query.hit.primID, info.material, query.hit.u, query.hit.v};
}

bool EmbreeScene::occluded(const glm::dvec3& origin, const Direction& direction) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay ray = make_ray(origin, direction, state_->shadow_tnear);
  rtcOccluded1(state_->scene, &context, &ray);
  return ray.tfar < 0.0f;
}

}  // namespace pem::reference
