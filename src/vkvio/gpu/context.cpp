// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/gpu/context.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>

#include "vkvio/gpu/instance.hpp"
#include "vkvio/gpu/vk_check.hpp"

namespace vkvio::gpu {
namespace {

VKAPI_ATTR VkBool32 VKAPI_CALL on_validation_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                     VkDebugUtilsMessageTypeFlagsEXT /*type*/,
                                                     const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
  auto* counter = static_cast<ValidationCounter*>(user);
  const bool error = (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) != 0;
  if (error) {
    ++counter->errors;
  } else {
    ++counter->warnings;
  }
  fmt::print(stderr, "vulkan validation {}: {}\n", error ? "error" : "warning",
             data != nullptr && data->pMessage != nullptr ? data->pMessage : "(no message)");
  return VK_FALSE;
}

int type_rank(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 0;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 1;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return 3;
    default: return 4;
  }
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string device_list(const std::vector<DeviceInfo>& devices) {
  std::string out;
  for (const auto& d : devices) out += fmt::format("{}[{}] {}", out.empty() ? "" : ", ", d.index, d.name);
  return out;
}

}  // namespace

uint32_t select_device(const std::vector<DeviceInfo>& devices, const std::string& selector) {
  if (devices.empty()) {
    const char* icd = std::getenv("VK_DRIVER_FILES");
    throw Error(
        fmt::format("no Vulkan device found (VK_DRIVER_FILES={}); install a Vulkan driver "
                    "(e.g. mesa-vulkan-drivers for lavapipe)",
                    icd != nullptr ? icd : "unset"));
  }
  if (selector.empty()) {
    const auto best = std::min_element(devices.begin(), devices.end(), [](const DeviceInfo& a, const DeviceInfo& b) {
      return type_rank(a.type) < type_rank(b.type);
    });
    return best->index;
  }
  if (std::all_of(selector.begin(), selector.end(), [](unsigned char c) { return std::isdigit(c) != 0; })) {
    const auto index = static_cast<uint32_t>(std::stoul(selector));
    if (index >= devices.size()) {
      throw Error(fmt::format("--device {}: no such device index (devices: {}; `vkvio devices` lists them)", selector,
                              device_list(devices)));
    }
    return index;
  }
  for (const auto& d : devices) {
    if (lower(d.name).find(lower(selector)) != std::string::npos) return d.index;
  }
  throw Error(fmt::format("--device '{}': no device name contains it (devices: {}; `vkvio devices` lists them)",
                          selector, device_list(devices)));
}

Context::Context(const ContextOptions& options) {
  Instance& instance = Instance::get(options.validation);
  if (options.validation && !instance.validation_enabled()) {
    throw Error(
        "validation was requested after the process's Vulkan instance was created without it; "
        "set VKVIO_VALIDATION=1 or ask for validation on the first Context");
  }
  const std::vector<DeviceInfo> devices = enumerate_devices();
  const uint32_t index = select_device(devices, options.device);
  info_ = devices[index];

  uint32_t count = 0;
  VKVIO_VK_CHECK(vkEnumeratePhysicalDevices(instance.handle(), &count, nullptr));
  std::vector<VkPhysicalDevice> physical(count);
  VKVIO_VK_CHECK(vkEnumeratePhysicalDevices(instance.handle(), &count, physical.data()));
  physical_device_ = physical[index];

  if (const std::string unmet = unmet_requirements(info_, options.requirements); !unmet.empty()) throw Error(unmet);

  if (instance.validation_enabled()) {
    VkDebugUtilsMessengerCreateInfoEXT messenger_info{};
    messenger_info.sType = VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT;
    messenger_info.messageSeverity =
        VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    messenger_info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                                 VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                                 VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    messenger_info.pfnUserCallback = on_validation_message;
    messenger_info.pUserData = counter_.get();
    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance.handle(), "vkCreateDebugUtilsMessengerEXT"));
    if (create == nullptr) throw Error("vkGetInstanceProcAddr(vkCreateDebugUtilsMessengerEXT) returned null");
    VKVIO_VK_CHECK(create(instance.handle(), &messenger_info, nullptr, &messenger_));
  }

  const float priority = 1.0f;
  VkDeviceQueueCreateInfo queue_info{};
  queue_info.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO;
  queue_info.queueFamilyIndex = info_.compute_queue_family;
  queue_info.queueCount = 1;
  queue_info.pQueuePriorities = &priority;

  VkPhysicalDevice16BitStorageFeatures storage16{};
  storage16.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_16BIT_STORAGE_FEATURES;
  storage16.storageBuffer16BitAccess = VK_TRUE;
  VkPhysicalDeviceFeatures2 features{};
  features.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2;
  features.pNext = &storage16;

  VkDeviceCreateInfo device_info{};
  device_info.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO;
  device_info.pNext = &features;
  device_info.queueCreateInfoCount = 1;
  device_info.pQueueCreateInfos = &queue_info;
  VKVIO_VK_CHECK(vkCreateDevice(physical_device_, &device_info, nullptr, &device_));
  vkGetDeviceQueue(device_, info_.compute_queue_family, 0, &queue_);

  vkGetPhysicalDeviceMemoryProperties(physical_device_, &memory_);
  VkPhysicalDeviceProperties properties{};
  vkGetPhysicalDeviceProperties(physical_device_, &properties);
  non_coherent_atom_size_ = std::max<VkDeviceSize>(1, properties.limits.nonCoherentAtomSize);
}

Context::~Context() {
  if (device_ != VK_NULL_HANDLE) {
    vkDeviceWaitIdle(device_);
    vkDestroyDevice(device_, nullptr);
  }
  if (messenger_ != VK_NULL_HANDLE) {
    VkInstance instance = Instance::get(false).handle();
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroy != nullptr) destroy(instance, messenger_, nullptr);
  }
}

uint32_t Context::find_memory_type(uint32_t type_bits, VkMemoryPropertyFlags required, VkMemoryPropertyFlags preferred,
                                   VkMemoryPropertyFlags avoided, const char* purpose) const {
  int best = -1;
  int best_score = -1;
  for (uint32_t i = 0; i < memory_.memoryTypeCount; ++i) {
    if ((type_bits & (1u << i)) == 0) continue;
    const VkMemoryPropertyFlags flags = memory_.memoryTypes[i].propertyFlags;
    if ((flags & required) != required) continue;
    const int score = ((flags & preferred) == preferred ? 2 : 0) + ((flags & avoided) == 0 ? 1 : 0);
    if (score > best_score) {
      best = static_cast<int>(i);
      best_score = score;
    }
  }
  if (best < 0) throw Error(fmt::format("GPU '{}' lacks a memory type for {}", info_.name, purpose));
  return static_cast<uint32_t>(best);
}

VkMemoryPropertyFlags Context::memory_type_flags(uint32_t type_index) const {
  return memory_.memoryTypes[type_index].propertyFlags;
}

}  // namespace vkvio::gpu
