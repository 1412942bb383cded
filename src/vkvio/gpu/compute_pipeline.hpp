// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <initializer_list>
#include <span>
#include <string>
#include <vector>

#include "vkvio/gpu/spirv_blob.hpp"

namespace vkvio::gpu {

class Buffer;
class Context;

/// How a compute pipeline is built: storage-buffer bindings 0..n-1 in set 0, one push-constant block,
/// and 32-bit specialisation constants with ids 0..k-1 (workgroup shape, subgroup size, pattern and
/// cell size are all set this way, so one SPIR-V module serves every device).
struct ComputePipelineDesc {
  SpirvBlob shader;
  uint32_t num_storage_buffers = 0;
  uint32_t push_constant_bytes = 0;
  std::vector<uint32_t> specialization;  ///< value of constant_id i at index i
};

/// A compute pipeline with its descriptor-set layout and pipeline layout (one handle each, freed together).
class ComputePipeline {
 public:
  ComputePipeline() = default;
  ComputePipeline(const Context& context, const ComputePipelineDesc& desc);
  ComputePipeline(ComputePipeline&& other) noexcept;
  ComputePipeline& operator=(ComputePipeline&& other) noexcept;
  ComputePipeline(const ComputePipeline&) = delete;
  ComputePipeline& operator=(const ComputePipeline&) = delete;
  ~ComputePipeline();

  [[nodiscard]] VkPipeline handle() const { return pipeline_; }
  [[nodiscard]] VkPipelineLayout layout() const { return layout_; }
  [[nodiscard]] VkDescriptorSetLayout set_layout() const { return set_layout_; }
  [[nodiscard]] uint32_t num_storage_buffers() const { return num_storage_buffers_; }
  [[nodiscard]] uint32_t push_constant_bytes() const { return push_constant_bytes_; }
  [[nodiscard]] const std::string& name() const { return name_; }

 private:
  void release() noexcept;
  VkDevice device_ = VK_NULL_HANDLE;
  VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
  uint32_t num_storage_buffers_ = 0;
  uint32_t push_constant_bytes_ = 0;
  std::string name_;
};

/// A whole buffer or a byte range of one, bound to one storage-buffer binding.
struct BufferBinding {
  const Buffer* buffer = nullptr;
  VkDeviceSize offset = 0;
  VkDeviceSize range = VK_WHOLE_SIZE;
  BufferBinding(const Buffer& b) : buffer(&b) {}  // NOLINT(google-explicit-constructor): reads naturally at call sites
  BufferBinding(const Buffer& b, VkDeviceSize offset_bytes, VkDeviceSize range_bytes)
      : buffer(&b), offset(offset_bytes), range(range_bytes) {}
};

/// One descriptor set (with its own small pool) written once at start-up: the resources of the fixed
/// pipeline never change, so nothing is allocated or updated per frame.
class DescriptorSet {
 public:
  DescriptorSet() = default;
  DescriptorSet(const Context& context, const ComputePipeline& pipeline, std::span<const BufferBinding> bindings);
  DescriptorSet(const Context& context, const ComputePipeline& pipeline, std::initializer_list<BufferBinding> bindings)
      : DescriptorSet(context, pipeline, std::span<const BufferBinding>(bindings.begin(), bindings.size())) {}
  DescriptorSet(DescriptorSet&& other) noexcept;
  DescriptorSet& operator=(DescriptorSet&& other) noexcept;
  DescriptorSet(const DescriptorSet&) = delete;
  DescriptorSet& operator=(const DescriptorSet&) = delete;
  ~DescriptorSet();

  [[nodiscard]] VkDescriptorSet handle() const { return set_; }

 private:
  void release() noexcept;
  VkDevice device_ = VK_NULL_HANDLE;
  VkDescriptorPool pool_ = VK_NULL_HANDLE;
  VkDescriptorSet set_ = VK_NULL_HANDLE;
};

}  // namespace vkvio::gpu
