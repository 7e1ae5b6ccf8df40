#include "gpu/compute_kernel.hpp"

#include <string>
#include <utility>

#include "gpu/vk_result.hpp"

namespace pem::gpu {

Expected<DescriptorArena> DescriptorArena::create(Context& ctx, uint32_t max_sets, uint32_t max_buffers) {
  DescriptorArena arena;
  arena.ctx_ = &ctx;
  const VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, max_buffers};
  VkDescriptorPoolCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  info.maxSets = max_sets;
  info.poolSizeCount = 1;
  info.pPoolSizes = &size;
  PEM_VK(vkCreateDescriptorPool(ctx.device(), &info, nullptr, &arena.pool_));
  return arena;
}

DescriptorArena& DescriptorArena::operator=(DescriptorArena&& other) noexcept {
  if (this != &other) {
    this->~DescriptorArena();
    ctx_ = std::exchange(other.ctx_, nullptr);
    pool_ = std::exchange(other.pool_, VK_NULL_HANDLE);
  }
  return *this;
}

DescriptorArena::~DescriptorArena() {
  if (ctx_ && pool_) vkDestroyDescriptorPool(ctx_->device(), pool_, nullptr);
  ctx_ = nullptr;
  pool_ = VK_NULL_HANDLE;
}

Expected<VkDescriptorSet> DescriptorArena::allocate(VkDescriptorSetLayout layout,
                                                    std::span<const Buffer* const> buffers) {
  VkDescriptorSetAllocateInfo alloc{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  alloc.descriptorPool = pool_;
  alloc.descriptorSetCount = 1;
  alloc.pSetLayouts = &layout;
  VkDescriptorSet set = VK_NULL_HANDLE;
  PEM_VK(vkAllocateDescriptorSets(ctx_->device(), &alloc, &set));
  std::vector<VkDescriptorBufferInfo> infos(buffers.size());
  std::vector<VkWriteDescriptorSet> writes(buffers.size());
  for (size_t i = 0; i < buffers.size(); ++i) {
    infos[i] = {buffers[i]->handle(), 0, VK_WHOLE_SIZE};
    writes[i] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    writes[i].dstSet = set;
    writes[i].dstBinding = uint32_t(i);
    writes[i].descriptorCount = 1;
    writes[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    writes[i].pBufferInfo = &infos[i];
  }
  vkUpdateDescriptorSets(ctx_->device(), uint32_t(writes.size()), writes.data(), 0, nullptr);
  return set;
}

Expected<ComputeKernel> ComputeKernel::create(Context& ctx, std::span<const uint32_t> spirv, uint32_t buffer_count,
                                              uint32_t push_constant_bytes) {
  ComputeKernel k;
  k.ctx_ = &ctx;
  k.buffer_count_ = buffer_count;
  k.push_bytes_ = push_constant_bytes;

  std::vector<VkDescriptorSetLayoutBinding> bindings(buffer_count);
  for (uint32_t i = 0; i < buffer_count; ++i)
    bindings[i] = {i, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
  VkDescriptorSetLayoutCreateInfo set_info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  set_info.bindingCount = buffer_count;
  set_info.pBindings = bindings.data();
  PEM_VK(vkCreateDescriptorSetLayout(ctx.device(), &set_info, nullptr, &k.set_layout_));

  const VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, push_constant_bytes};
  VkPipelineLayoutCreateInfo layout_info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  layout_info.setLayoutCount = 1;
  layout_info.pSetLayouts = &k.set_layout_;
  layout_info.pushConstantRangeCount = push_constant_bytes ? 1 : 0;
  layout_info.pPushConstantRanges = push_constant_bytes ? &range : nullptr;
  PEM_VK(vkCreatePipelineLayout(ctx.device(), &layout_info, nullptr, &k.layout_));

  VkShaderModuleCreateInfo module_info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  module_info.codeSize = spirv.size_bytes();
  module_info.pCode = spirv.data();
  VkShaderModule module = VK_NULL_HANDLE;
  PEM_VK(vkCreateShaderModule(ctx.device(), &module_info, nullptr, &module));

  VkComputePipelineCreateInfo pipe_info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  pipe_info.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
  pipe_info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  pipe_info.stage.module = module;
  pipe_info.stage.pName = "main";
  pipe_info.layout = k.layout_;
  const VkResult result = vkCreateComputePipelines(ctx.device(), VK_NULL_HANDLE, 1, &pipe_info, nullptr, &k.pipeline_);
  vkDestroyShaderModule(ctx.device(), module, nullptr);
  if (result != VK_SUCCESS) return vk_error(result, "vkCreateComputePipelines");
  return k;
}

ComputeKernel& ComputeKernel::operator=(ComputeKernel&& other) noexcept {
  if (this != &other) {
    this->~ComputeKernel();
    ctx_ = std::exchange(other.ctx_, nullptr);
    set_layout_ = std::exchange(other.set_layout_, VK_NULL_HANDLE);
    layout_ = std::exchange(other.layout_, VK_NULL_HANDLE);
    pipeline_ = std::exchange(other.pipeline_, VK_NULL_HANDLE);
    buffer_count_ = other.buffer_count_;
    push_bytes_ = other.push_bytes_;
  }
  return *this;
}

ComputeKernel::~ComputeKernel() {
  if (!ctx_) return;
  vkDestroyPipeline(ctx_->device(), pipeline_, nullptr);
  vkDestroyPipelineLayout(ctx_->device(), layout_, nullptr);
  vkDestroyDescriptorSetLayout(ctx_->device(), set_layout_, nullptr);
  ctx_ = nullptr;
}

Status ComputeKernel::record(VkCommandBuffer cmd, DescriptorArena& arena, std::span<const Buffer* const> buffers,
                             std::span<const std::byte> push_constants, uint32_t groups_x, uint32_t groups_y,
                             uint32_t groups_z) const {
  if (buffers.size() != buffer_count_ || push_constants.size() != push_bytes_)
    return make_error(ErrorCode::Internal, "compute kernel bound with " + std::to_string(buffers.size()) +
                                               " buffers and " + std::to_string(push_constants.size()) +
                                               " push-constant bytes; it takes " + std::to_string(buffer_count_) +
                                               " and " + std::to_string(push_bytes_));
  PEM_TRY(set, arena.allocate(set_layout_, buffers));
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_, 0, 1, &set, 0, nullptr);
  if (push_bytes_)
    vkCmdPushConstants(cmd, layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, push_bytes_, push_constants.data());
  vkCmdDispatch(cmd, groups_x, groups_y, groups_z);
  VkMemoryBarrier barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  barrier.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
  barrier.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_READ_BIT |
                          VK_ACCESS_HOST_READ_BIT;
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                       VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_HOST_BIT,
                       0, 1, &barrier, 0, nullptr, 0, nullptr);
  return ok_status();
}

}  // namespace pem::gpu
