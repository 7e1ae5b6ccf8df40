#pragma once
// What each quality preset means when the request leaves a knob unset: points of the
// measured front (docs/quality.md). The service sizes work with the same values.
#include <cstdint>

#include "render_request.hpp"

namespace pem::api {

inline uint32_t preset_lights(Quality q) { return q == Quality::Draft ? 8 : q == Quality::High ? 128 : 32; }
inline uint32_t preset_shadow_map_size(Quality q) { return q == Quality::High ? 1024 : 512; }
inline constexpr uint32_t kDefaultReferenceSamples = 256;

inline uint32_t request_lights(const RenderRequest& r) { return r.lights.value_or(preset_lights(r.quality)); }
inline uint32_t request_shadow_map_size(const RenderRequest& r) {
  return r.shadow_map_size.value_or(preset_shadow_map_size(r.quality));
}

}  // namespace pem::api
