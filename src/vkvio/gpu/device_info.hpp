// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <string>
#include <vector>

namespace vkvio::gpu {

struct QueueFamilyInfo {
  uint32_t index = 0;
  VkQueueFlags flags = 0;
  uint32_t queue_count = 0;
  uint32_t timestamp_valid_bits = 0;
};

/// What the passes need to know about a physical device (and what `vkvio devices` prints).
struct DeviceInfo {
  uint32_t index = 0;  ///< position in vkEnumeratePhysicalDevices
  std::string name;
  VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
  uint32_t vendor_id = 0;
  uint32_t device_id = 0;
  uint32_t api_version = 0;
  uint32_t driver_version = 0;
  std::string driver_name;  ///< VkPhysicalDeviceDriverProperties (Vulkan 1.2), else ""
  std::string driver_info;
  uint32_t subgroup_size = 0;
  uint32_t min_subgroup_size = 0;  ///< subgroup size control (Vulkan 1.3), else = subgroup_size
  uint32_t max_subgroup_size = 0;
  VkSubgroupFeatureFlags subgroup_operations = 0;
  VkShaderStageFlags subgroup_stages = 0;
  uint32_t shared_memory_bytes = 0;  ///< maxComputeSharedMemorySize
  uint32_t max_workgroup_invocations = 0;
  uint32_t max_workgroup_size[3] = {0, 0, 0};
  float timestamp_period_ns = 0;
  bool timestamp_compute_and_graphics = false;
  bool storage_buffer_16bit = false;  ///< storageBuffer16BitAccess
  uint64_t device_local_bytes = 0;
  std::vector<QueueFamilyInfo> queue_families;
  uint32_t compute_queue_family = 0;  ///< the family a Context would use
  bool compute_only_family = false;   ///< true when that family has no graphics bit

  /// Subgroup arithmetic (reductions) in compute shaders: what the subgroup variant of tracking needs.
  [[nodiscard]] bool has_subgroup_arithmetic() const {
    return (subgroup_operations & VK_SUBGROUP_FEATURE_ARITHMETIC_BIT) != 0 &&
           (subgroup_stages & VK_SHADER_STAGE_COMPUTE_BIT) != 0;
  }
  [[nodiscard]] bool timestamps_supported() const;
  [[nodiscard]] std::string type_name() const;
  [[nodiscard]] std::string api_version_string() const;
  /// Driver version decoded the way the vendor encodes it (NVIDIA 10.8.8.6 bits, else Vulkan style).
  [[nodiscard]] std::string driver_version_string() const;
};

/// What a device must have for a Context to be made on it. The defaults are what every VkVIO pass
/// needs; a caller adds its own limits (a shared-memory size, subgroup arithmetic).
struct DeviceRequirements {
  uint32_t min_api_version = VK_API_VERSION_1_1;
  bool storage_buffer_16bit = true;        ///< the 16-bit pyramid storage
  uint32_t min_shared_memory_bytes = 0;    ///< maxComputeSharedMemorySize
  uint32_t min_workgroup_invocations = 0;  ///< maxComputeWorkGroupInvocations
  bool subgroup_arithmetic = false;        ///< subgroup reductions in compute shaders
};

/// "" when `info` meets `required`; else one line naming the device, each missing feature or limit
/// with the device's value and the one required, and where to look for another device.
std::string unmet_requirements(const DeviceInfo& info, const DeviceRequirements& required);

/// "ARITHMETIC|BALLOT|…" for VkSubgroupFeatureFlags.
std::string subgroup_operations_string(VkSubgroupFeatureFlags flags);
/// "COMPUTE|FRAGMENT|…" for VkShaderStageFlags.
std::string shader_stages_string(VkShaderStageFlags flags);
/// "GRAPHICS|COMPUTE|TRANSFER|…" for VkQueueFlags.
std::string queue_flags_string(VkQueueFlags flags);

/// Queries one physical device.
DeviceInfo query_device_info(VkPhysicalDevice physical_device, uint32_t index);

/// Every Vulkan device of the process-wide instance (empty when there is none).
std::vector<DeviceInfo> enumerate_devices();

}  // namespace vkvio::gpu
