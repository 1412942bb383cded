// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/gpu/instance.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "vkvio/gpu/vk_check.hpp"

namespace vkvio::gpu {
namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

bool has_layer(const char* name) {
  uint32_t count = 0;
  VKVIO_VK_CHECK(vkEnumerateInstanceLayerProperties(&count, nullptr));
  std::vector<VkLayerProperties> layers(count);
  VKVIO_VK_CHECK(vkEnumerateInstanceLayerProperties(&count, layers.data()));
  return std::any_of(layers.begin(), layers.end(),
                     [&](const VkLayerProperties& l) { return std::strcmp(l.layerName, name) == 0; });
}

bool has_extension(const char* name) {
  uint32_t count = 0;
  VKVIO_VK_CHECK(vkEnumerateInstanceExtensionProperties(nullptr, &count, nullptr));
  std::vector<VkExtensionProperties> extensions(count);
  VKVIO_VK_CHECK(vkEnumerateInstanceExtensionProperties(nullptr, &count, extensions.data()));
  return std::any_of(extensions.begin(), extensions.end(),
                     [&](const VkExtensionProperties& e) { return std::strcmp(e.extensionName, name) == 0; });
}

}  // namespace

bool validation_requested_by_environment() {
  const char* value = std::getenv("VKVIO_VALIDATION");
  return value != nullptr && *value != '\0' && std::string(value) != "0";
}

Instance& Instance::get(bool want_validation) {
  // A function-local static: created once, thread-safe, destroyed after main returns.
  static Instance instance(want_validation || validation_requested_by_environment());
  return instance;
}

Instance::Instance(bool validation) {
  uint32_t loader_version = VK_API_VERSION_1_0;
  VKVIO_VK_CHECK(vkEnumerateInstanceVersion(&loader_version));
  if (loader_version < VK_API_VERSION_1_1) {
    throw Error(fmt::format("Vulkan loader is version {}.{}; VkVIO needs Vulkan 1.1 or newer",
                            VK_API_VERSION_MAJOR(loader_version), VK_API_VERSION_MINOR(loader_version)));
  }
  api_version_ = std::min<uint32_t>(loader_version, VK_API_VERSION_1_3);

  std::vector<const char*> layers;
  std::vector<const char*> extensions;
  if (validation) {
    if (!has_layer(kValidationLayer)) {
      throw Error(fmt::format("validation requested but layer {} is not installed (Debian: vulkan-validationlayers)",
                              kValidationLayer));
    }
    if (!has_extension(VK_EXT_DEBUG_UTILS_EXTENSION_NAME)) {
      throw Error(
          fmt::format("validation requested but instance extension {} is missing", VK_EXT_DEBUG_UTILS_EXTENSION_NAME));
    }
    layers.push_back(kValidationLayer);
    extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  }

  VkApplicationInfo app{};
  app.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO;
  app.pApplicationName = "vkvio";
  app.pEngineName = "vkvio";
  app.apiVersion = api_version_;

  VkInstanceCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO;
  info.pApplicationInfo = &app;
  info.enabledLayerCount = static_cast<uint32_t>(layers.size());
  info.ppEnabledLayerNames = layers.data();
  info.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  const VkResult created = vkCreateInstance(&info, nullptr, &instance_);
  if (created != VK_SUCCESS) {
    // Without a driver the loader says VK_ERROR_INCOMPATIBLE_DRIVER; name where it looked.
    const char* driver_files = std::getenv("VK_DRIVER_FILES");
    const char* icd_filenames = std::getenv("VK_ICD_FILENAMES");
    throw VulkanError(fmt::format("{} (VK_DRIVER_FILES={}{})", vk_error_message("vkCreateInstance", created),
                                  driver_files != nullptr ? driver_files : "unset",
                                  icd_filenames != nullptr ? fmt::format(", VK_ICD_FILENAMES={}", icd_filenames) : ""),
                      created);
  }
  validation_ = validation;
}

Instance::~Instance() {
  if (instance_ != VK_NULL_HANDLE) vkDestroyInstance(instance_, nullptr);
}

}  // namespace vkvio::gpu
