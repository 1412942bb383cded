// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <vulkan/vulkan.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include "vkvio/gpu/device_info.hpp"

namespace vkvio::gpu {

struct ContextOptions {
  /// "" = the best device (discrete > integrated > virtual > CPU); all digits = the device index;
  /// anything else = the first device whose name contains it (case-insensitive).
  std::string device;
  /// Enables VK_LAYER_KHRONOS_validation (also enabled by VKVIO_VALIDATION=1); messages are counted.
  bool validation = false;
  /// Features and limits the device must have; Context throws naming the ones it lacks.
  DeviceRequirements requirements;
};

/// Counts validation-layer messages of one Context (shared with the debug callback).
struct ValidationCounter {
  std::atomic<int> errors{0};
  std::atomic<int> warnings{0};
};

/// One logical device with one compute queue. It outlives every object made from it, and does not
/// move (they keep a reference to it).
class Context {
 public:
  explicit Context(const ContextOptions& options = {});
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  ~Context();

  [[nodiscard]] VkDevice device() const { return device_; }
  [[nodiscard]] VkPhysicalDevice physical_device() const { return physical_device_; }
  [[nodiscard]] VkQueue queue() const { return queue_; }
  [[nodiscard]] uint32_t queue_family() const { return info_.compute_queue_family; }
  [[nodiscard]] const DeviceInfo& info() const { return info_; }
  [[nodiscard]] bool validation_enabled() const { return messenger_ != VK_NULL_HANDLE; }
  /// Validation errors + warnings reported since this Context was made (0 when validation is off).
  [[nodiscard]] int validation_message_count() const { return counter_->errors + counter_->warnings; }
  [[nodiscard]] int validation_error_count() const { return counter_->errors; }

  /// A memory type index with all `required` and, if possible, all `preferred` and none of `avoided` flags.
  [[nodiscard]] uint32_t find_memory_type(uint32_t type_bits, VkMemoryPropertyFlags required,
                                          VkMemoryPropertyFlags preferred, VkMemoryPropertyFlags avoided,
                                          const char* purpose) const;
  [[nodiscard]] VkMemoryPropertyFlags memory_type_flags(uint32_t type_index) const;
  [[nodiscard]] VkDeviceSize non_coherent_atom_size() const { return non_coherent_atom_size_; }

 private:
  VkPhysicalDevice physical_device_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  std::unique_ptr<ValidationCounter> counter_ = std::make_unique<ValidationCounter>();
  DeviceInfo info_;
  VkPhysicalDeviceMemoryProperties memory_{};
  VkDeviceSize non_coherent_atom_size_ = 1;
};

/// Picks a device per ContextOptions::device (see there); throws vkvio::Error listing the devices.
uint32_t select_device(const std::vector<DeviceInfo>& devices, const std::string& selector);

}  // namespace vkvio::gpu
