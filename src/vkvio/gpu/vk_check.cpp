// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/gpu/vk_check.hpp"

namespace vkvio::gpu {

std::string vk_result_name(VkResult result) {
  switch (result) {
#define VKVIO_RESULT_CASE(name) \
  case name: return #name;
    VKVIO_RESULT_CASE(VK_SUCCESS)
    VKVIO_RESULT_CASE(VK_NOT_READY)
    VKVIO_RESULT_CASE(VK_TIMEOUT)
    VKVIO_RESULT_CASE(VK_EVENT_SET)
    VKVIO_RESULT_CASE(VK_EVENT_RESET)
    VKVIO_RESULT_CASE(VK_INCOMPLETE)
    VKVIO_RESULT_CASE(VK_ERROR_OUT_OF_HOST_MEMORY)
    VKVIO_RESULT_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
    VKVIO_RESULT_CASE(VK_ERROR_INITIALIZATION_FAILED)
    VKVIO_RESULT_CASE(VK_ERROR_DEVICE_LOST)
    VKVIO_RESULT_CASE(VK_ERROR_MEMORY_MAP_FAILED)
    VKVIO_RESULT_CASE(VK_ERROR_LAYER_NOT_PRESENT)
    VKVIO_RESULT_CASE(VK_ERROR_EXTENSION_NOT_PRESENT)
    VKVIO_RESULT_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
    VKVIO_RESULT_CASE(VK_ERROR_INCOMPATIBLE_DRIVER)
    VKVIO_RESULT_CASE(VK_ERROR_TOO_MANY_OBJECTS)
    VKVIO_RESULT_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED)
    VKVIO_RESULT_CASE(VK_ERROR_FRAGMENTED_POOL)
    VKVIO_RESULT_CASE(VK_ERROR_UNKNOWN)
    VKVIO_RESULT_CASE(VK_ERROR_OUT_OF_POOL_MEMORY)
    VKVIO_RESULT_CASE(VK_ERROR_INVALID_EXTERNAL_HANDLE)
    VKVIO_RESULT_CASE(VK_ERROR_FRAGMENTATION)
    VKVIO_RESULT_CASE(VK_ERROR_INVALID_OPAQUE_CAPTURE_ADDRESS)
#undef VKVIO_RESULT_CASE
    default: return "VkResult(" + std::to_string(static_cast<int>(result)) + ")";
  }
}

std::string vk_result_meaning(VkResult result) {
  switch (result) {
    case VK_ERROR_INCOMPATIBLE_DRIVER:
    case VK_ERROR_INITIALIZATION_FAILED:
      return "no usable Vulkan driver (install one, e.g. Debian's mesa-vulkan-drivers for the CPU driver lavapipe or "
             "the GPU vendor's, or point VK_DRIVER_FILES at its ICD .json)";
    case VK_ERROR_DEVICE_LOST:
      return "the GPU device was lost (driver reset, GPU hang or the GPU went away): nothing more can run on it";
    case VK_ERROR_OUT_OF_DEVICE_MEMORY:
      return "the GPU is out of memory (free it from other programs, or use smaller images or fewer cameras)";
    case VK_ERROR_OUT_OF_HOST_MEMORY: return "out of host memory";
    case VK_ERROR_FEATURE_NOT_PRESENT:
    case VK_ERROR_EXTENSION_NOT_PRESENT:
      return "the device lacks a feature VkVIO needs (`vkvio devices` lists what each device has)";
    case VK_ERROR_LAYER_NOT_PRESENT:
      return "a requested layer is not installed (validation: Debian's vulkan-validationlayers)";
    case VK_TIMEOUT: return "the GPU did not finish in time (hung?)";
    default: return "";
  }
}

std::string vk_error_message(const char* call_text, VkResult result) {
  const std::string call(call_text);
  const std::string function = call.substr(0, call.find('('));
  const std::string meaning = vk_result_meaning(result);
  return fmt::format("{} failed: {}{}{}", function, vk_result_name(result), meaning.empty() ? "" : ": ", meaning);
}

void throw_vk_error(const char* call_text, VkResult result) {
  throw VulkanError(vk_error_message(call_text, result), result);
}

}  // namespace vkvio::gpu
