#include "gpu/raster_pipeline.hpp"

#include <string>
#include <utility>

#include "gpu/vk_result.hpp"

namespace pem::gpu {
namespace {

Expected<VkShaderModule> make_module(VkDevice device, std::span<const uint32_t> spirv) {
  VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  info.codeSize = spirv.size_bytes();
  info.pCode = spirv.data();
  VkShaderModule module = VK_NULL_HANDLE;
  PEM_VK(vkCreateShaderModule(device, &info, nullptr, &module));
  return module;
}

uint32_t attribute_bytes(VkFormat format) {
  switch (format) {
    case VK_FORMAT_R32G32_SFLOAT: return 8;
    case VK_FORMAT_R32G32B32_SFLOAT: return 12;
    case VK_FORMAT_R32G32B32A32_SFLOAT: return 16;
    default: return 0;
  }
}

}  // namespace

RasterTargets& RasterTargets::operator=(RasterTargets&& other) noexcept {
  if (this != &other) {
    this->~RasterTargets();
    colors = std::move(other.colors);
    depth = std::move(other.depth);
    framebuffer = std::exchange(other.framebuffer, VK_NULL_HANDLE);
    width = other.width;
    height = other.height;
    ctx = std::exchange(other.ctx, nullptr);
  }
  return *this;
}

RasterTargets::~RasterTargets() {
  if (ctx && framebuffer) vkDestroyFramebuffer(ctx->device(), framebuffer, nullptr);
  framebuffer = VK_NULL_HANDLE;
  ctx = nullptr;
}

Expected<RasterPipeline> RasterPipeline::create(Context& ctx, const RasterPipelineDesc& desc) {
  RasterPipeline p;
  p.ctx_ = &ctx;
  p.color_formats_ = desc.color_formats;
  p.depth_format_ = desc.depth_format;
  p.push_bytes_ = desc.push_constant_bytes;
  p.storage_buffers_ = desc.storage_buffers;
  const bool has_fragment = !desc.fragment_spirv.empty();
  p.stages_ = VK_SHADER_STAGE_VERTEX_BIT | (has_fragment ? VK_SHADER_STAGE_FRAGMENT_BIT : 0);
  const bool has_depth = desc.depth_format != VK_FORMAT_UNDEFINED;

  std::vector<VkAttachmentDescription> attachments;
  std::vector<VkAttachmentReference> color_refs;
  for (VkFormat f : desc.color_formats) {
    color_refs.push_back({uint32_t(attachments.size()), VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL});
    attachments.push_back({0, f, VK_SAMPLE_COUNT_1_BIT, VK_ATTACHMENT_LOAD_OP_CLEAR, VK_ATTACHMENT_STORE_OP_STORE,
                           VK_ATTACHMENT_LOAD_OP_DONT_CARE, VK_ATTACHMENT_STORE_OP_DONT_CARE,
                           VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL});
  }
  const VkAttachmentReference depth_ref{uint32_t(attachments.size()), VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
  if (has_depth)
    attachments.push_back({0, desc.depth_format, VK_SAMPLE_COUNT_1_BIT, VK_ATTACHMENT_LOAD_OP_CLEAR,
                           VK_ATTACHMENT_STORE_OP_STORE, VK_ATTACHMENT_LOAD_OP_DONT_CARE,
                           VK_ATTACHMENT_STORE_OP_DONT_CARE, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL});
  VkSubpassDescription subpass{};
  subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  subpass.colorAttachmentCount = uint32_t(color_refs.size());
  subpass.pColorAttachments = color_refs.data();
  subpass.pDepthStencilAttachment = has_depth ? &depth_ref : nullptr;
  // Make the attachments' writes visible to later compute shaders and copies.
  VkSubpassDependency after{};
  after.srcSubpass = 0;
  after.dstSubpass = VK_SUBPASS_EXTERNAL;
  after.srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
  after.dstStageMask = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT;
  after.srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
  after.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_TRANSFER_READ_BIT;
  VkRenderPassCreateInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
  rp.attachmentCount = uint32_t(attachments.size());
  rp.pAttachments = attachments.data();
  rp.subpassCount = 1;
  rp.pSubpasses = &subpass;
  rp.dependencyCount = 1;
  rp.pDependencies = &after;
  PEM_VK(vkCreateRenderPass(ctx.device(), &rp, nullptr, &p.render_pass_));

  std::vector<VkDescriptorSetLayoutBinding> bindings(desc.storage_buffers);
  for (uint32_t i = 0; i < desc.storage_buffers; ++i)
    bindings[i] = {i, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, p.stages_, nullptr};
  VkDescriptorSetLayoutCreateInfo set_info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  set_info.bindingCount = uint32_t(bindings.size());
  set_info.pBindings = bindings.data();
  PEM_VK(vkCreateDescriptorSetLayout(ctx.device(), &set_info, nullptr, &p.set_layout_));
  const VkPushConstantRange range{p.stages_, 0, desc.push_constant_bytes};
  VkPipelineLayoutCreateInfo layout_info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  layout_info.setLayoutCount = 1;
  layout_info.pSetLayouts = &p.set_layout_;
  layout_info.pushConstantRangeCount = desc.push_constant_bytes ? 1 : 0;
  layout_info.pPushConstantRanges = desc.push_constant_bytes ? &range : nullptr;
  PEM_VK(vkCreatePipelineLayout(ctx.device(), &layout_info, nullptr, &p.layout_));

  PEM_TRY(vert, make_module(ctx.device(), desc.vertex_spirv));
  VkShaderModule frag = VK_NULL_HANDLE;
  if (has_fragment) {
    auto frag_module = make_module(ctx.device(), desc.fragment_spirv);
    if (!frag_module.ok()) {
      vkDestroyShaderModule(ctx.device(), vert, nullptr);
      return frag_module.error();
    }
    frag = *frag_module;
  }
  VkPipelineShaderStageCreateInfo stages[2] = {{VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO},
                                               {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO}};
  stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
  stages[0].module = vert;
  stages[0].pName = "main";
  stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
  stages[1].module = frag;
  stages[1].pName = "main";

  std::vector<VkVertexInputBindingDescription> vb;
  std::vector<VkVertexInputAttributeDescription> va;
  for (uint32_t i = 0; i < desc.vertex_attributes.size(); ++i) {
    const uint32_t stride = attribute_bytes(desc.vertex_attributes[i]);
    if (stride == 0) return make_error(ErrorCode::Internal, "unsupported vertex attribute format");
    vb.push_back({i, stride, VK_VERTEX_INPUT_RATE_VERTEX});
    va.push_back({i, i, desc.vertex_attributes[i], 0});
  }
  VkPipelineVertexInputStateCreateInfo vertex_input{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  vertex_input.vertexBindingDescriptionCount = uint32_t(vb.size());
  vertex_input.pVertexBindingDescriptions = vb.data();
  vertex_input.vertexAttributeDescriptionCount = uint32_t(va.size());
  vertex_input.pVertexAttributeDescriptions = va.data();
  VkPipelineInputAssemblyStateCreateInfo assembly{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  assembly.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  VkPipelineViewportStateCreateInfo viewport{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
  viewport.viewportCount = 1;
  viewport.scissorCount = 1;
  VkPipelineRasterizationStateCreateInfo raster{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  raster.polygonMode = VK_POLYGON_MODE_FILL;
  raster.cullMode = desc.cull;
  raster.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
  raster.lineWidth = 1.0f;
  raster.depthBiasEnable = desc.depth_bias_slope != 0.0f || desc.depth_bias_constant != 0.0f;
  raster.depthBiasSlopeFactor = desc.depth_bias_slope;
  raster.depthBiasConstantFactor = desc.depth_bias_constant;
  VkPipelineMultisampleStateCreateInfo multisample{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  multisample.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
  VkPipelineDepthStencilStateCreateInfo depth{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
  depth.depthTestEnable = has_depth;
  depth.depthWriteEnable = has_depth;
  depth.depthCompareOp = desc.depth_compare;
  std::vector<VkPipelineColorBlendAttachmentState> blend(desc.color_formats.size());
  for (auto& b : blend) b.colorWriteMask = 0xF;
  VkPipelineColorBlendStateCreateInfo blending{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  blending.attachmentCount = uint32_t(blend.size());
  blending.pAttachments = blend.data();
  const VkDynamicState dynamic_states[] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
  VkPipelineDynamicStateCreateInfo dynamic{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
  dynamic.dynamicStateCount = 2;
  dynamic.pDynamicStates = dynamic_states;

  VkGraphicsPipelineCreateInfo info{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
  info.stageCount = has_fragment ? 2 : 1;
  info.pStages = stages;
  info.pVertexInputState = &vertex_input;
  info.pInputAssemblyState = &assembly;
  info.pViewportState = &viewport;
  info.pRasterizationState = &raster;
  info.pMultisampleState = &multisample;
  info.pDepthStencilState = &depth;
  info.pColorBlendState = &blending;
  info.pDynamicState = &dynamic;
  info.layout = p.layout_;
  info.renderPass = p.render_pass_;
  const VkResult result = vkCreateGraphicsPipelines(ctx.device(), VK_NULL_HANDLE, 1, &info, nullptr, &p.pipeline_);
  vkDestroyShaderModule(ctx.device(), vert, nullptr);
  if (frag) vkDestroyShaderModule(ctx.device(), frag, nullptr);
  if (result != VK_SUCCESS) return vk_error(result, "vkCreateGraphicsPipelines");
  return p;
}

RasterPipeline& RasterPipeline::operator=(RasterPipeline&& other) noexcept {
  if (this != &other) {
    this->~RasterPipeline();
    ctx_ = std::exchange(other.ctx_, nullptr);
    render_pass_ = std::exchange(other.render_pass_, VK_NULL_HANDLE);
    set_layout_ = std::exchange(other.set_layout_, VK_NULL_HANDLE);
    layout_ = std::exchange(other.layout_, VK_NULL_HANDLE);
    pipeline_ = std::exchange(other.pipeline_, VK_NULL_HANDLE);
    color_formats_ = std::move(other.color_formats_);
    depth_format_ = other.depth_format_;
    push_bytes_ = other.push_bytes_;
    storage_buffers_ = other.storage_buffers_;
    stages_ = other.stages_;
  }
  return *this;
}

RasterPipeline::~RasterPipeline() {
  if (!ctx_) return;
  vkDestroyPipeline(ctx_->device(), pipeline_, nullptr);
  vkDestroyPipelineLayout(ctx_->device(), layout_, nullptr);
  vkDestroyDescriptorSetLayout(ctx_->device(), set_layout_, nullptr);
  vkDestroyRenderPass(ctx_->device(), render_pass_, nullptr);
  ctx_ = nullptr;
}

Expected<RasterTargets> RasterPipeline::make_targets(uint32_t width, uint32_t height) const {
  RasterTargets t;
  t.ctx = ctx_;
  t.width = width;
  t.height = height;
  std::vector<VkImageView> views;
  for (VkFormat f : color_formats_) {
    PEM_TRY(img, DeviceImage::create(*ctx_, width, height, f,
                                     VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_STORAGE_BIT));
    views.push_back(img.view());
    t.colors.push_back(std::move(img));
  }
  if (depth_format_ != VK_FORMAT_UNDEFINED) {
    PEM_TRY(img, DeviceImage::create(*ctx_, width, height, depth_format_,
                                     VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT));
    views.push_back(img.view());
    t.depth = std::move(img);
  }
  VkFramebufferCreateInfo fb{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
  fb.renderPass = render_pass_;
  fb.attachmentCount = uint32_t(views.size());
  fb.pAttachments = views.data();
  fb.width = width;
  fb.height = height;
  fb.layers = 1;
  PEM_VK(vkCreateFramebuffer(ctx_->device(), &fb, nullptr, &t.framebuffer));
  return t;
}

Status RasterPipeline::record(VkCommandBuffer cmd, DescriptorArena& arena, const RasterTargets& targets,
                              std::span<const Buffer* const> vertex_buffers, const Buffer& index_buffer,
                              std::span<const Buffer* const> storage_buffers, std::span<const DrawRange> draws,
                              const float clear_color[4], float clear_depth) const {
  if (storage_buffers.size() != storage_buffers_)
    return make_error(ErrorCode::Internal, "raster pipeline bound with the wrong number of storage buffers");
  std::vector<VkClearValue> clears(color_formats_.size());
  for (auto& c : clears) c.color = {{clear_color[0], clear_color[1], clear_color[2], clear_color[3]}};
  if (depth_format_ != VK_FORMAT_UNDEFINED) {
    VkClearValue d{};
    d.depthStencil = {clear_depth, 0};
    clears.push_back(d);
  }
  VkRenderPassBeginInfo begin{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
  begin.renderPass = render_pass_;
  begin.framebuffer = targets.framebuffer;
  begin.renderArea = {{0, 0}, {targets.width, targets.height}};
  begin.clearValueCount = uint32_t(clears.size());
  begin.pClearValues = clears.data();
  vkCmdBeginRenderPass(cmd, &begin, VK_SUBPASS_CONTENTS_INLINE);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_);
  const VkViewport viewport{0, 0, float(targets.width), float(targets.height), 0.0f, 1.0f};
  const VkRect2D scissor{{0, 0}, {targets.width, targets.height}};
  vkCmdSetViewport(cmd, 0, 1, &viewport);
  vkCmdSetScissor(cmd, 0, 1, &scissor);
  if (storage_buffers_ > 0) {
    PEM_TRY(set, arena.allocate(set_layout_, storage_buffers));
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout_, 0, 1, &set, 0, nullptr);
  }
  std::vector<VkBuffer> handles;
  std::vector<VkDeviceSize> offsets(vertex_buffers.size(), 0);
  for (const Buffer* b : vertex_buffers) handles.push_back(b->handle());
  if (!handles.empty()) vkCmdBindVertexBuffers(cmd, 0, uint32_t(handles.size()), handles.data(), offsets.data());
  vkCmdBindIndexBuffer(cmd, index_buffer.handle(), 0, VK_INDEX_TYPE_UINT32);
  for (const DrawRange& d : draws) {
    if (d.push_constants.size() != push_bytes_) {
      vkCmdEndRenderPass(cmd);
      return make_error(ErrorCode::Internal, "draw with the wrong push-constant size");
    }
    if (push_bytes_)
      vkCmdPushConstants(cmd, layout_, stages_, 0, push_bytes_, d.push_constants.data());
    vkCmdDrawIndexed(cmd, d.index_count, 1, d.first_index, 0, 0);
  }
  vkCmdEndRenderPass(cmd);
  return ok_status();
}

}  // namespace pem::gpu
