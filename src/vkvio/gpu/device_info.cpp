// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/gpu/device_info.hpp"

#include <fmt/format.h>

#include <utility>

#include "vkvio/gpu/instance.hpp"
#include "vkvio/gpu/vk_check.hpp"

namespace vkvio::gpu {
namespace {

std::string join_flags(uint32_t flags, std::initializer_list<std::pair<uint32_t, const char*>> names) {
  std::string out;
  for (const auto& [bit, name] : names) {
    if ((flags & bit) == 0) continue;
    if (!out.empty()) out += '|';
    out += name;
  }
  return out.empty() ? "none" : out;
}

}  // namespace

std::string subgroup_operations_string(VkSubgroupFeatureFlags flags) {
  return join_flags(flags, {{VK_SUBGROUP_FEATURE_BASIC_BIT, "BASIC"},
                            {VK_SUBGROUP_FEATURE_VOTE_BIT, "VOTE"},
                            {VK_SUBGROUP_FEATURE_ARITHMETIC_BIT, "ARITHMETIC"},
                            {VK_SUBGROUP_FEATURE_BALLOT_BIT, "BALLOT"},
                            {VK_SUBGROUP_FEATURE_SHUFFLE_BIT, "SHUFFLE"},
                            {VK_SUBGROUP_FEATURE_SHUFFLE_RELATIVE_BIT, "SHUFFLE_RELATIVE"},
                            {VK_SUBGROUP_FEATURE_CLUSTERED_BIT, "CLUSTERED"},
                            {VK_SUBGROUP_FEATURE_QUAD_BIT, "QUAD"}});
}

std::string shader_stages_string(VkShaderStageFlags flags) {
  return join_flags(flags, {{VK_SHADER_STAGE_VERTEX_BIT, "VERTEX"},
                            {VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT, "TESS_CONTROL"},
                            {VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT, "TESS_EVAL"},
                            {VK_SHADER_STAGE_GEOMETRY_BIT, "GEOMETRY"},
                            {VK_SHADER_STAGE_FRAGMENT_BIT, "FRAGMENT"},
                            {VK_SHADER_STAGE_COMPUTE_BIT, "COMPUTE"}});
}

std::string queue_flags_string(VkQueueFlags flags) {
  return join_flags(flags, {{VK_QUEUE_GRAPHICS_BIT, "GRAPHICS"},
                            {VK_QUEUE_COMPUTE_BIT, "COMPUTE"},
                            {VK_QUEUE_TRANSFER_BIT, "TRANSFER"},
                            {VK_QUEUE_SPARSE_BINDING_BIT, "SPARSE"},
                            {VK_QUEUE_PROTECTED_BIT, "PROTECTED"}});
}

bool DeviceInfo::timestamps_supported() const {
  return timestamp_period_ns > 0 && queue_families.size() > compute_queue_family &&
         queue_families[compute_queue_family].timestamp_valid_bits > 0;
}

std::string DeviceInfo::type_name() const {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete GPU";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated GPU";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual GPU";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "CPU";
    default: return "other";
  }
}

std::string DeviceInfo::api_version_string() const {
  return fmt::format("{}.{}.{}", VK_API_VERSION_MAJOR(api_version), VK_API_VERSION_MINOR(api_version),
                     VK_API_VERSION_PATCH(api_version));
}

std::string DeviceInfo::driver_version_string() const {
  constexpr uint32_t kNvidia = 0x10DE;
  if (vendor_id == kNvidia) {
    return fmt::format("{}.{}.{}.{}", (driver_version >> 22) & 0x3FF, (driver_version >> 14) & 0xFF,
                       (driver_version >> 6) & 0xFF, driver_version & 0x3F);
  }
  return fmt::format("{}.{}.{}", VK_API_VERSION_MAJOR(driver_version), VK_API_VERSION_MINOR(driver_version),
                     VK_API_VERSION_PATCH(driver_version));
}

DeviceInfo query_device_info(VkPhysicalDevice physical_device, uint32_t index) {
  DeviceInfo info;
  info.index = index;

  VkPhysicalDeviceProperties basic{};
  vkGetPhysicalDeviceProperties(physical_device, &basic);
  const bool has_1_2 = basic.apiVersion >= VK_API_VERSION_1_2;
  const bool has_1_3 =
      basic.apiVersion >= VK_API_VERSION_1_3 && Instance::get(false).api_version() >= VK_API_VERSION_1_3;

  VkPhysicalDeviceSubgroupProperties subgroup{};
  subgroup.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES;
  VkPhysicalDeviceDriverProperties driver{};
  driver.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES;
  VkPhysicalDeviceSubgroupSizeControlProperties size_control{};
  size_control.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_SIZE_CONTROL_PROPERTIES;
  VkPhysicalDeviceProperties2 properties{};
  properties.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2;
  properties.pNext = &subgroup;
  if (has_1_2) subgroup.pNext = &driver;
  if (has_1_3) (has_1_2 ? driver.pNext : subgroup.pNext) = &size_control;
  vkGetPhysicalDeviceProperties2(physical_device, &properties);
  const VkPhysicalDeviceProperties& p = properties.properties;

  info.name = p.deviceName;
  info.type = p.deviceType;
  info.vendor_id = p.vendorID;
  info.device_id = p.deviceID;
  info.api_version = p.apiVersion;
  info.driver_version = p.driverVersion;
  if (has_1_2) {
    info.driver_name = driver.driverName;
    info.driver_info = driver.driverInfo;
  }
  info.subgroup_size = subgroup.subgroupSize;
  info.min_subgroup_size = has_1_3 ? size_control.minSubgroupSize : subgroup.subgroupSize;
  info.max_subgroup_size = has_1_3 ? size_control.maxSubgroupSize : subgroup.subgroupSize;
  info.subgroup_operations = subgroup.supportedOperations;
  info.subgroup_stages = subgroup.supportedStages;
  info.shared_memory_bytes = p.limits.maxComputeSharedMemorySize;
  info.max_workgroup_invocations = p.limits.maxComputeWorkGroupInvocations;
  for (int i = 0; i < 3; ++i) info.max_workgroup_size[i] = p.limits.maxComputeWorkGroupSize[i];
  info.timestamp_period_ns = p.limits.timestampPeriod;
  info.timestamp_compute_and_graphics = p.limits.timestampComputeAndGraphics == VK_TRUE;

  VkPhysicalDevice16BitStorageFeatures storage16{};
  storage16.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_16BIT_STORAGE_FEATURES;
  VkPhysicalDeviceFeatures2 features{};
  features.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2;
  features.pNext = &storage16;
  vkGetPhysicalDeviceFeatures2(physical_device, &features);
  info.storage_buffer_16bit = storage16.storageBuffer16BitAccess == VK_TRUE;

  VkPhysicalDeviceMemoryProperties memory{};
  vkGetPhysicalDeviceMemoryProperties(physical_device, &memory);
  for (uint32_t h = 0; h < memory.memoryHeapCount; ++h) {
    if ((memory.memoryHeaps[h].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT) != 0) {
      info.device_local_bytes = std::max<uint64_t>(info.device_local_bytes, memory.memoryHeaps[h].size);
    }
  }

  uint32_t family_count = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(physical_device, &family_count, nullptr);
  std::vector<VkQueueFamilyProperties> families(family_count);
  vkGetPhysicalDeviceQueueFamilyProperties(physical_device, &family_count, families.data());
  bool found = false;
  for (uint32_t f = 0; f < family_count; ++f) {
    info.queue_families.push_back({f, families[f].queueFlags, families[f].queueCount, families[f].timestampValidBits});
    const bool compute = (families[f].queueFlags & VK_QUEUE_COMPUTE_BIT) != 0;
    const bool graphics = (families[f].queueFlags & VK_QUEUE_GRAPHICS_BIT) != 0;
    // A compute-only family (async compute) does not share its queue with rendering work.
    if (compute && (!found || (!graphics && !info.compute_only_family))) {
      info.compute_queue_family = f;
      info.compute_only_family = !graphics;
      found = true;
    }
  }
  if (!found) info.compute_queue_family = UINT32_MAX;
  return info;
}

std::vector<DeviceInfo> enumerate_devices() {
  VkInstance instance = Instance::get(false).handle();
  uint32_t count = 0;
  VKVIO_VK_CHECK(vkEnumeratePhysicalDevices(instance, &count, nullptr));
  std::vector<VkPhysicalDevice> devices(count);
  VKVIO_VK_CHECK(vkEnumeratePhysicalDevices(instance, &count, devices.data()));
  std::vector<DeviceInfo> out;
  for (uint32_t i = 0; i < count; ++i) out.push_back(query_device_info(devices[i], i));
  return out;
}

std::string unmet_requirements(const DeviceInfo& info, const DeviceRequirements& required) {
  std::string missing;
  const auto add = [&](const std::string& what) { missing += (missing.empty() ? "" : ", ") + what; };
  if (info.api_version < required.min_api_version) {
    add(fmt::format("Vulkan {}.{} (it has {})", VK_API_VERSION_MAJOR(required.min_api_version),
                    VK_API_VERSION_MINOR(required.min_api_version), info.api_version_string()));
  }
  if (info.compute_queue_family == UINT32_MAX) add("a compute queue");
  if (required.storage_buffer_16bit && !info.storage_buffer_16bit)
    add("storageBuffer16BitAccess (16-bit pyramid storage)");
  if (info.shared_memory_bytes < required.min_shared_memory_bytes) {
    add(fmt::format("maxComputeSharedMemorySize {} B (it has {} B)", required.min_shared_memory_bytes,
                    info.shared_memory_bytes));
  }
  if (info.max_workgroup_invocations < required.min_workgroup_invocations) {
    add(fmt::format("maxComputeWorkGroupInvocations {} (it has {})", required.min_workgroup_invocations,
                    info.max_workgroup_invocations));
  }
  if (required.subgroup_arithmetic && !info.has_subgroup_arithmetic()) add("subgroup arithmetic in compute shaders");
  if (missing.empty()) return "";
  return fmt::format(
      "GPU [{}] '{}' lacks what VkVIO needs: {}; `vkvio devices` lists every device's features and limits, "
      "--device picks another",
      info.index, info.name, missing);
}

}  // namespace vkvio::gpu
