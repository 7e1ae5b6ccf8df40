#pragma once
// A compute pipeline whose bindings are storage buffers 0..n-1 of set 0, with an
// optional push-constant block. Descriptor sets come from a DescriptorArena that lives
// as long as the submission that uses them.
#include <cstdint>
#include <span>
#include <vector>

#include <vulkan/vulkan.h>

#include "core/expected.hpp"
#include "gpu/buffer.hpp"
#include "gpu/context.hpp"

namespace pem::gpu {

class DescriptorArena {
 public:
  static Expected<DescriptorArena> create(Context& ctx, uint32_t max_sets, uint32_t max_buffers);
  DescriptorArena() = default;
  DescriptorArena(DescriptorArena&& other) noexcept { *this = std::move(other); }
  DescriptorArena& operator=(DescriptorArena&& other) noexcept;
  ~DescriptorArena();

  Expected<VkDescriptorSet> allocate(VkDescriptorSetLayout layout, std::span<const Buffer* const> buffers);

 private:
  Context* ctx_ = nullptr;
  VkDescriptorPool pool_ = VK_NULL_HANDLE;
};

class ComputeKernel {
 public:
  static Expected<ComputeKernel> create(Context& ctx, std::span<const uint32_t> spirv, uint32_t buffer_count,
                                        uint32_t push_constant_bytes);
  ComputeKernel() = default;
  ComputeKernel(ComputeKernel&& other) noexcept { *this = std::move(other); }
  ComputeKernel& operator=(ComputeKernel&& other) noexcept;
  ~ComputeKernel();

  // Records a dispatch of `groups` workgroups, followed by a barrier that makes its
  // writes visible to later compute shaders and transfers.
  Status record(VkCommandBuffer cmd, DescriptorArena& arena, std::span<const Buffer* const> buffers,
                std::span<const std::byte> push_constants, uint32_t groups_x, uint32_t groups_y = 1,
                uint32_t groups_z = 1) const;

 private:
  Context* ctx_ = nullptr;
  VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
  uint32_t buffer_count_ = 0;
  uint32_t push_bytes_ = 0;
};

template <class T>
std::span<const std::byte> push_bytes(const T& value) {
  return std::as_bytes(std::span<const T>(&value, 1));
}

}  // namespace pem::gpu
