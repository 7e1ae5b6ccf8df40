#pragma once
// Rasterises the scene from the camera into a G-buffer: per pixel centre, the world
// position and coverage, the shading normal (viewer side), and the base colour.
#include "core/expected.hpp"
#include "frame/camera.hpp"
#include "frame/gpu_mesh.hpp"
#include "gpu/context.hpp"
#include "gpu/raster_pipeline.hpp"
#include "image/image.hpp"

namespace pem {

struct GBuffer {
  gpu::RasterTargets targets;  // colors[0] position+coverage, [1] normal+material, [2] albedo
};

class GBufferPass {
 public:
  static Expected<GBufferPass> create(gpu::Context& ctx);
  Expected<GBuffer> render(const GpuMesh& mesh, const CameraBasis& camera) const;

 private:
  gpu::Context* ctx_ = nullptr;
  gpu::RasterPipeline pipeline_;
};

// Host copies of the G-buffer's images, RGBA float each, for tests and tools.
Expected<Image> download_target(const gpu::DeviceImage& image);

}  // namespace pem
