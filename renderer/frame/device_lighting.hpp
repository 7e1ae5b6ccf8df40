#pragma once
// What the shading pass reads of a probe and its lighting, on the device: the probe itself
// (mirror lookups, the background) and the PEM levels a glossiness range needs, packed
// sparse with their table and blend variances. Made once per lighting and range; a session
// keeps it between frames, so a further view uploads only its own G-buffer and lights.
#include <cstddef>
#include <cstdint>

#include "core/expected.hpp"
#include "gpu/buffer.hpp"
#include "gpu/context.hpp"
#include "gpu/probe_buffers.hpp"
#include "image/image.hpp"
#include "lighting/probe_lighting.hpp"

namespace pem {

struct DeviceLighting {
  uint32_t lights = 0;
  uint32_t built_levels = 0;  // per light, the levels packed (those the range needs)
  gpu::Buffer pem_texels;     // float RGB, each level's footprint after the one before
  gpu::Buffer pem_table;      // PemLevelEntry per light and packed level
  gpu::Buffer variances;      // the blend variance of each packed level
  gpu::ProbeBuffers probe;
  size_t bytes() const;
};

// `probe`: at full resolution. Without lights (the mirror) it holds the probe alone.
Expected<DeviceLighting> upload_lighting(gpu::Context& ctx, const Image& probe, const ProbeLighting& lighting,
                                         double min_glossiness, double max_glossiness);

}  // namespace pem
