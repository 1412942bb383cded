// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <vulkan/vulkan.h>

#include <string>

#include "vkvio/core/error.hpp"

namespace vkvio::gpu {

/// The name of a VkResult ("VK_ERROR_DEVICE_LOST"), or its number when unknown.
std::string vk_result_name(VkResult result);

/// What a failing VkResult means for the user and what to do about it, in words ("the GPU was
/// lost: ..."); "" for results without a known remedy.
std::string vk_result_meaning(VkResult result);

/// A failed Vulkan call: a vkvio::Error that keeps the VkResult, so callers can tell a lost
/// device or an exhausted memory from a programming error and add their own remedy.
class VulkanError : public Error {
 public:
  VulkanError(const std::string& message, VkResult result) : Error(message), result_(result) {}
  [[nodiscard]] VkResult result() const { return result_; }

 private:
  VkResult result_;
};

/// "<function> failed: <VkResult name>: <meaning>" for `call_text` "vkFoo(a, b)" (the arguments
/// are left out: they say nothing to a user).
std::string vk_error_message(const char* call_text, VkResult result);

/// Throws VulkanError with vk_error_message.
[[noreturn]] void throw_vk_error(const char* call_text, VkResult result);

}  // namespace vkvio::gpu

/// Checks a Vulkan call; on failure throws vkvio::Error naming the call and the VkResult.
#define VKVIO_VK_CHECK(call)                                                                   \
  do {                                                                                         \
    const VkResult vkvio_vk_result_ = (call);                                                  \
    if (vkvio_vk_result_ != VK_SUCCESS) ::vkvio::gpu::throw_vk_error(#call, vkvio_vk_result_); \
  } while (false)
