// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <vulkan/vulkan.h>

#include <string>

#include "vkvio/core/error.hpp"

namespace vkvio::gpu {

/// The name of a VkResult ("VK_ERROR_DEVICE_LOST"), or its number when unknown.
std::string vk_result_name(VkResult result);

/// Throws vkvio::Error "<call> failed: <VkResult name>".
[[noreturn]] void throw_vk_error(const char* call_text, VkResult result);

}  // namespace vkvio::gpu

/// Checks a Vulkan call; on failure throws vkvio::Error naming the call and the VkResult.
#define VKVIO_VK_CHECK(call)                                                       \
  do {                                                                             \
    const VkResult vkvio_vk_result_ = (call);                                      \
    if (vkvio_vk_result_ != VK_SUCCESS) ::vkvio::gpu::throw_vk_error(#call, vkvio_vk_result_); \
  } while (false)
