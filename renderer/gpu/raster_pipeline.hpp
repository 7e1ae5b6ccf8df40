#pragma once
// A graphics pipeline and the render pass it draws into: colour attachments of given
// formats plus an optional depth attachment, vertex attributes from one buffer each, a
// push-constant block and storage buffers 0..n-1 of set 0 (shared by both stages).
// Attachments end in VK_IMAGE_LAYOUT_GENERAL, like every DeviceImage at rest.
#include <cstdint>
#include <span>
#include <vector>

#include <vulkan/vulkan.h>

#include "core/expected.hpp"
#include "gpu/buffer.hpp"
#include "gpu/compute_kernel.hpp"
#include "gpu/context.hpp"
#include "gpu/image.hpp"

namespace pem::gpu {

struct RasterPipelineDesc {
  std::span<const uint32_t> vertex_spirv;
  std::span<const uint32_t> fragment_spirv;  // empty: no fragment stage (depth only)
  std::vector<VkFormat> vertex_attributes;  // attribute i reads binding i, tightly packed
  std::vector<VkFormat> color_formats;
  VkFormat depth_format = VK_FORMAT_UNDEFINED;  // UNDEFINED: no depth attachment
  VkCompareOp depth_compare = VK_COMPARE_OP_GREATER;  // reversed Z: nearer is larger
  VkCullModeFlags cull = VK_CULL_MODE_NONE;
  float depth_bias_slope = 0.0f;     // slope-scaled depth bias (shadow maps)
  float depth_bias_constant = 0.0f;
  uint32_t push_constant_bytes = 0;
  uint32_t storage_buffers = 0;
};

// The images one draw writes; create them with make_targets.
struct RasterTargets {
  std::vector<DeviceImage> colors;
  DeviceImage depth;
  VkFramebuffer framebuffer = VK_NULL_HANDLE;
  uint32_t width = 0, height = 0;
  Context* ctx = nullptr;

  RasterTargets() = default;
  RasterTargets(RasterTargets&& other) noexcept { *this = std::move(other); }
  RasterTargets& operator=(RasterTargets&& other) noexcept;
  ~RasterTargets();
};

struct DrawRange {
  uint32_t first_index = 0;
  uint32_t index_count = 0;
  std::span<const std::byte> push_constants;  // per draw, the size of the pipeline's block
};

class RasterPipeline {
 public:
  static Expected<RasterPipeline> create(Context& ctx, const RasterPipelineDesc& desc);
  RasterPipeline() = default;
  RasterPipeline(RasterPipeline&& other) noexcept { *this = std::move(other); }
  RasterPipeline& operator=(RasterPipeline&& other) noexcept;
  ~RasterPipeline();

  Expected<RasterTargets> make_targets(uint32_t width, uint32_t height) const;

  // Clears the targets (colour to `clear_color`, depth to `clear_depth`) and draws the
  // indexed ranges; all in one render pass.
  Status record(VkCommandBuffer cmd, DescriptorArena& arena, const RasterTargets& targets,
                std::span<const Buffer* const> vertex_buffers, const Buffer& index_buffer,
                std::span<const Buffer* const> storage_buffers, std::span<const DrawRange> draws,
                const float clear_color[4], float clear_depth) const;

 private:
  Context* ctx_ = nullptr;
  VkRenderPass render_pass_ = VK_NULL_HANDLE;
  VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
  std::vector<VkFormat> color_formats_;
  VkFormat depth_format_ = VK_FORMAT_UNDEFINED;
  VkShaderStageFlags stages_ = VK_SHADER_STAGE_VERTEX_BIT;
  uint32_t push_bytes_ = 0;
  uint32_t storage_buffers_ = 0;
};

}  // namespace pem::gpu
