// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>

namespace vkvio::gpu {

/// The process-wide VkInstance. There is exactly one per process, created on first use and destroyed
/// at exit: on the NVIDIA driver a second vkCreateInstance after destroying the first one failed, so
/// the instance is never torn down while the program runs. Whether the Khronos validation layer is
/// enabled is decided at creation: on when the first caller asks for it or when the environment
/// variable VKVIO_VALIDATION is set to a non-zero value.
class Instance {
 public:
  /// Returns the process's instance, creating it on the first call.
  static Instance& get(bool want_validation);

  Instance(const Instance&) = delete;
  Instance& operator=(const Instance&) = delete;
  ~Instance();

  [[nodiscard]] VkInstance handle() const { return instance_; }
  [[nodiscard]] bool validation_enabled() const { return validation_; }
  [[nodiscard]] uint32_t api_version() const { return api_version_; }

 private:
  explicit Instance(bool validation);
  VkInstance instance_ = VK_NULL_HANDLE;
  bool validation_ = false;
  uint32_t api_version_ = VK_API_VERSION_1_1;
};

/// True when VKVIO_VALIDATION is set to something other than "" or "0".
bool validation_requested_by_environment();

}  // namespace vkvio::gpu
