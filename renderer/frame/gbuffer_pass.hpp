#pragma once
// Rasterises the scene from the camera into a G-buffer: per pixel centre, the world
// position and coverage, the shading normal (viewer side), the base colour and the rest
// of the metallic-roughness inputs.
#include "core/expected.hpp"
#include "frame/camera.hpp"
#include "frame/gpu_mesh.hpp"
#include "gpu/context.hpp"
#include "gpu/raster_pipeline.hpp"
#include "image/image.hpp"

namespace pem {

struct GBuffer {
  // colors[0] position + coverage, [1] shading normal + material index, [2] base colour +
  // alpha, [3] metallic, roughness, unlit, [4] emission, [5] the triangle's normal.
  gpu::RasterTargets targets;
};

// What a surface takes from its material. The overrides of spec/conventions.md use the
// base colour only: vertex normals, no emission, every surface opaque.
enum class SurfaceInputs { BaseColour, MetallicRoughness };

class GBufferPass {
 public:
  static Expected<GBufferPass> create(gpu::Context& ctx);
  Expected<GBuffer> render(const GpuMesh& mesh, const CameraBasis& camera,
                           SurfaceInputs inputs = SurfaceInputs::BaseColour) const;

 private:
  gpu::Context* ctx_ = nullptr;
  gpu::RasterPipeline pipeline_;
};

// Host copies of the G-buffer's images, RGBA float each, for tests and tools.
Expected<Image> download_target(const gpu::DeviceImage& image);

}  // namespace pem
