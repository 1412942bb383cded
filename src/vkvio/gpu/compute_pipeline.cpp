// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/gpu/compute_pipeline.hpp"

#include <utility>

#include "vkvio/gpu/buffer.hpp"
#include "vkvio/gpu/context.hpp"
#include "vkvio/gpu/vk_check.hpp"

namespace vkvio::gpu {

ComputePipeline::ComputePipeline(const Context& context, const ComputePipelineDesc& desc)
    : device_(context.device()),
      num_storage_buffers_(desc.num_storage_buffers),
      push_constant_bytes_(desc.push_constant_bytes),
      name_(desc.shader.name) {
  VKVIO_ENSURE(!desc.shader.words.empty(), "shader '{}' is empty", name_);
  VkShaderModule module = VK_NULL_HANDLE;
  try {
    std::vector<VkDescriptorSetLayoutBinding> bindings(desc.num_storage_buffers);
    for (uint32_t i = 0; i < desc.num_storage_buffers; ++i) {
      bindings[i].binding = i;
      bindings[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
      bindings[i].descriptorCount = 1;
      bindings[i].stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
    }
    VkDescriptorSetLayoutCreateInfo set_info{};
    set_info.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO;
    set_info.bindingCount = desc.num_storage_buffers;
    set_info.pBindings = bindings.data();
    VKVIO_VK_CHECK(vkCreateDescriptorSetLayout(device_, &set_info, nullptr, &set_layout_));

    VkPushConstantRange push{};
    push.stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
    push.size = desc.push_constant_bytes;
    VkPipelineLayoutCreateInfo layout_info{};
    layout_info.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
    layout_info.setLayoutCount = 1;
    layout_info.pSetLayouts = &set_layout_;
    layout_info.pushConstantRangeCount = desc.push_constant_bytes > 0 ? 1 : 0;
    layout_info.pPushConstantRanges = &push;
    VKVIO_VK_CHECK(vkCreatePipelineLayout(device_, &layout_info, nullptr, &layout_));

    VkShaderModuleCreateInfo module_info{};
    module_info.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO;
    module_info.codeSize = desc.shader.words.size() * sizeof(uint32_t);
    module_info.pCode = desc.shader.words.data();
    VKVIO_VK_CHECK(vkCreateShaderModule(device_, &module_info, nullptr, &module));

    std::vector<VkSpecializationMapEntry> entries(desc.specialization.size());
    for (uint32_t i = 0; i < entries.size(); ++i) {
      entries[i].constantID = i;
      entries[i].offset = i * static_cast<uint32_t>(sizeof(uint32_t));
      entries[i].size = sizeof(uint32_t);
    }
    VkSpecializationInfo specialization{};
    specialization.mapEntryCount = static_cast<uint32_t>(entries.size());
    specialization.pMapEntries = entries.data();
    specialization.dataSize = desc.specialization.size() * sizeof(uint32_t);
    specialization.pData = desc.specialization.data();

    VkComputePipelineCreateInfo pipeline_info{};
    pipeline_info.sType = VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO;
    pipeline_info.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
    pipeline_info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    pipeline_info.stage.module = module;
    pipeline_info.stage.pName = "main";
    pipeline_info.stage.pSpecializationInfo = entries.empty() ? nullptr : &specialization;
    pipeline_info.layout = layout_;
    const VkResult result = vkCreateComputePipelines(device_, VK_NULL_HANDLE, 1, &pipeline_info, nullptr, &pipeline_);
    if (result != VK_SUCCESS) {
      throw Error(fmt::format("vkCreateComputePipelines({}) failed: {}", name_, vk_result_name(result)));
    }
  } catch (...) {
    if (module != VK_NULL_HANDLE) vkDestroyShaderModule(device_, module, nullptr);
    release();
    throw;
  }
  vkDestroyShaderModule(device_, module, nullptr);  // the pipeline keeps what it needs
}

ComputePipeline::ComputePipeline(ComputePipeline&& other) noexcept { *this = std::move(other); }

ComputePipeline& ComputePipeline::operator=(ComputePipeline&& other) noexcept {
  if (this != &other) {
    release();
    device_ = std::exchange(other.device_, VK_NULL_HANDLE);
    set_layout_ = std::exchange(other.set_layout_, VK_NULL_HANDLE);
    layout_ = std::exchange(other.layout_, VK_NULL_HANDLE);
    pipeline_ = std::exchange(other.pipeline_, VK_NULL_HANDLE);
    num_storage_buffers_ = other.num_storage_buffers_;
    push_constant_bytes_ = other.push_constant_bytes_;
    name_ = std::move(other.name_);
  }
  return *this;
}

ComputePipeline::~ComputePipeline() { release(); }

void ComputePipeline::release() noexcept {
  if (device_ == VK_NULL_HANDLE) return;
  if (pipeline_ != VK_NULL_HANDLE) vkDestroyPipeline(device_, pipeline_, nullptr);
  if (layout_ != VK_NULL_HANDLE) vkDestroyPipelineLayout(device_, layout_, nullptr);
  if (set_layout_ != VK_NULL_HANDLE) vkDestroyDescriptorSetLayout(device_, set_layout_, nullptr);
  pipeline_ = VK_NULL_HANDLE;
  layout_ = VK_NULL_HANDLE;
  set_layout_ = VK_NULL_HANDLE;
}

DescriptorSet::DescriptorSet(const Context& context, const ComputePipeline& pipeline,
                             std::span<const BufferBinding> bindings)
    : device_(context.device()) {
  VKVIO_ENSURE(bindings.size() == pipeline.num_storage_buffers(), "pipeline '{}' has {} bindings, {} given",
               pipeline.name(), pipeline.num_storage_buffers(), bindings.size());
  VkDescriptorPoolSize size{};
  size.type = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  size.descriptorCount = std::max<uint32_t>(1, static_cast<uint32_t>(bindings.size()));
  VkDescriptorPoolCreateInfo pool_info{};
  pool_info.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
  pool_info.maxSets = 1;
  pool_info.poolSizeCount = 1;
  pool_info.pPoolSizes = &size;
  VKVIO_VK_CHECK(vkCreateDescriptorPool(device_, &pool_info, nullptr, &pool_));
  try {
    VkDescriptorSetLayout layout = pipeline.set_layout();
    VkDescriptorSetAllocateInfo allocate{};
    allocate.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
    allocate.descriptorPool = pool_;
    allocate.descriptorSetCount = 1;
    allocate.pSetLayouts = &layout;
    VKVIO_VK_CHECK(vkAllocateDescriptorSets(device_, &allocate, &set_));

    std::vector<VkDescriptorBufferInfo> infos(bindings.size());
    std::vector<VkWriteDescriptorSet> writes(bindings.size());
    for (std::size_t i = 0; i < bindings.size(); ++i) {
      VKVIO_ENSURE(bindings[i].buffer != nullptr && bindings[i].buffer->handle() != VK_NULL_HANDLE,
                   "pipeline '{}' binding {} has no buffer", pipeline.name(), i);
      infos[i] = {bindings[i].buffer->handle(), bindings[i].offset, bindings[i].range};
      writes[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
      writes[i].dstSet = set_;
      writes[i].dstBinding = static_cast<uint32_t>(i);
      writes[i].descriptorCount = 1;
      writes[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
      writes[i].pBufferInfo = &infos[i];
    }
    vkUpdateDescriptorSets(device_, static_cast<uint32_t>(writes.size()), writes.data(), 0, nullptr);
  } catch (...) {
    release();
    throw;
  }
}

DescriptorSet::DescriptorSet(DescriptorSet&& other) noexcept { *this = std::move(other); }

DescriptorSet& DescriptorSet::operator=(DescriptorSet&& other) noexcept {
  if (this != &other) {
    release();
    device_ = std::exchange(other.device_, VK_NULL_HANDLE);
    pool_ = std::exchange(other.pool_, VK_NULL_HANDLE);
    set_ = std::exchange(other.set_, VK_NULL_HANDLE);
  }
  return *this;
}

DescriptorSet::~DescriptorSet() { release(); }

void DescriptorSet::release() noexcept {
  if (device_ != VK_NULL_HANDLE && pool_ != VK_NULL_HANDLE) vkDestroyDescriptorPool(device_, pool_, nullptr);
  pool_ = VK_NULL_HANDLE;
  set_ = VK_NULL_HANDLE;
}

}  // namespace vkvio::gpu
