// SPDX-License-Identifier: BSD-3-Clause
// The environment faults a user meets (no driver, no such device, a device without a needed feature
// or limit, a lost device, GPU memory exhausted): each a message saying what it means and what to do.
#include <gtest/gtest.h>

#include "vkvio/gpu/context.hpp"
#include "vkvio/gpu/device_info.hpp"
#include "vkvio/gpu/gpu_test_support.hpp"
#include "vkvio/gpu/vk_check.hpp"

namespace vkvio::gpu {
namespace {

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(VkResultMessages, DeviceLostSaysSoAndNamesTheCallWithoutItsArguments) {
  const std::string m = vk_error_message("vkQueueSubmit(queue_, 1, &info, fence_)", VK_ERROR_DEVICE_LOST);
  EXPECT_EQ(m,
            "vkQueueSubmit failed: VK_ERROR_DEVICE_LOST: the GPU device was lost (driver reset, GPU hang or the GPU "
            "went away): nothing more can run on it");
}

TEST(VkResultMessages, EveryEnvironmentFaultHasAMeaning) {
  EXPECT_TRUE(contains(vk_result_meaning(VK_ERROR_INCOMPATIBLE_DRIVER), "no usable Vulkan driver"));
  EXPECT_TRUE(contains(vk_result_meaning(VK_ERROR_INCOMPATIBLE_DRIVER), "mesa-vulkan-drivers"));
  EXPECT_TRUE(contains(vk_result_meaning(VK_ERROR_INITIALIZATION_FAILED), "no usable Vulkan driver"));
  EXPECT_TRUE(contains(vk_result_meaning(VK_ERROR_OUT_OF_DEVICE_MEMORY), "the GPU is out of memory"));
  EXPECT_TRUE(contains(vk_result_meaning(VK_ERROR_OUT_OF_HOST_MEMORY), "out of host memory"));
  EXPECT_TRUE(contains(vk_result_meaning(VK_ERROR_FEATURE_NOT_PRESENT), "vkvio devices"));
  EXPECT_TRUE(contains(vk_result_meaning(VK_ERROR_EXTENSION_NOT_PRESENT), "vkvio devices"));
  EXPECT_TRUE(contains(vk_result_meaning(VK_TIMEOUT), "did not finish"));
  EXPECT_EQ(vk_result_meaning(VK_ERROR_FRAGMENTED_POOL), "");
  EXPECT_EQ(vk_error_message("vkFoo(x)", VK_ERROR_FRAGMENTED_POOL), "vkFoo failed: VK_ERROR_FRAGMENTED_POOL");
}

TEST(VkResultMessages, ThrownErrorsKeepTheResult) {
  try {
    throw_vk_error("vkWaitForFences(device_, 1, &fence_, VK_TRUE, UINT64_MAX)", VK_ERROR_DEVICE_LOST);
    FAIL() << "no throw";
  } catch (const VulkanError& e) {
    EXPECT_EQ(e.result(), VK_ERROR_DEVICE_LOST);
    EXPECT_TRUE(contains(e.what(), "vkWaitForFences failed: VK_ERROR_DEVICE_LOST: the GPU device was lost"));
  }
}

DeviceInfo capable_device() {
  DeviceInfo info;
  info.index = 1;
  info.name = "Test GPU";
  info.api_version = VK_API_VERSION_1_3;
  info.storage_buffer_16bit = true;
  info.shared_memory_bytes = 49152;
  info.max_workgroup_invocations = 1024;
  info.subgroup_operations = VK_SUBGROUP_FEATURE_ARITHMETIC_BIT;
  info.subgroup_stages = VK_SHADER_STAGE_COMPUTE_BIT;
  return info;
}

TEST(DeviceRequirements, ACapableDeviceMeetsThem) { EXPECT_EQ(unmet_requirements(capable_device(), {}), ""); }

TEST(DeviceRequirements, EveryMissingFeatureAndLimitIsNamedWithBothValues) {
  DeviceInfo info = capable_device();
  info.api_version = VK_API_VERSION_1_0;
  info.storage_buffer_16bit = false;
  info.subgroup_operations = 0;
  DeviceRequirements required;
  required.min_shared_memory_bytes = 65536;
  required.min_workgroup_invocations = 2048;
  required.subgroup_arithmetic = true;
  const std::string m = unmet_requirements(info, required);
  EXPECT_TRUE(contains(m, "GPU [1] 'Test GPU' lacks what VkVIO needs: Vulkan 1.1 (it has 1.0"));
  EXPECT_TRUE(contains(m, "storageBuffer16BitAccess"));
  EXPECT_TRUE(contains(m, "maxComputeSharedMemorySize 65536 B (it has 49152 B)"));
  EXPECT_TRUE(contains(m, "maxComputeWorkGroupInvocations 2048 (it has 1024)"));
  EXPECT_TRUE(contains(m, "subgroup arithmetic"));
  EXPECT_TRUE(contains(m, "`vkvio devices` lists every device's features and limits, --device picks another"));
  EXPECT_EQ(m.find('\n'), std::string::npos);
}

TEST(DeviceRequirements, AContextOnADeviceLackingAForcedLimitIsRefused) {
  VKVIO_REQUIRE_VULKAN();
  ContextOptions options = test::test_context_options();
  options.requirements.min_shared_memory_bytes = 1u << 30;  // no device has 1 GiB of shared memory
  try {
    Context context(options);
    FAIL() << "a context was made";
  } catch (const Error& e) {
    EXPECT_TRUE(contains(e.what(), "lacks what VkVIO needs: maxComputeSharedMemorySize 1073741824 B (it has"))
        << e.what();
  }
}

TEST(DeviceSelection, NoMatchingDeviceNamesTheDevicesAndTheCommand) {
  std::vector<DeviceInfo> devices{capable_device()};
  devices[0].index = 0;
  try {
    (void)select_device(devices, "nvidia");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "--device 'nvidia': no device name contains it (devices: [0] Test GPU; `vkvio devices` lists them)");
  }
  EXPECT_THROW((void)select_device(devices, "3"), Error);
  EXPECT_TRUE(contains(
      [&] {
        try {
          (void)select_device({}, "");
        } catch (const Error& e) {
          return std::string(e.what());
        }
        return std::string();
      }(),
      "no Vulkan device found"));
}

}  // namespace
}  // namespace vkvio::gpu
