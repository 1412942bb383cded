// SPDX-License-Identifier: BSD-3-Clause
// The Vulkan frontend's environment faults carry the user's way out: the CPU frontend.
#include <gtest/gtest.h>

#include "test_rigs.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/frontend/vulkan/environment_remedy.hpp"
#include "vkvio/frontend/vulkan/vulkan_frontend.hpp"
#include "vkvio/gpu/gpu_test_support.hpp"
#include "vulkan_test_support.hpp"

namespace vkvio::frontend::vulkan {
namespace {

TEST(VulkanFrontendEnvironment, ADeviceLackingAForcedLimitSaysSoAndNamesTheCpuFrontend) {
  VKVIO_REQUIRE_VULKAN();
  gpu::ContextOptions options = gpu::test::test_context_options();
  options.requirements.min_workgroup_invocations = 1u << 30;  // no device has that many
  try {
    VulkanFrontend frontend(FrontendConfig{}, vkvio::test::euroc_ds_calibration(), options);
    FAIL() << "the frontend was made";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("Vulkan frontend: GPU [", 0), 0u) << m;
    EXPECT_NE(m.find("maxComputeWorkGroupInvocations 1073741824"), std::string::npos) << m;
    EXPECT_NE(m.find("(the CPU frontend needs no GPU: --frontend cpu)"), std::string::npos) << m;
  }
}

TEST(VulkanFrontendEnvironment, NoMatchingDeviceNamesTheDevicesAndTheCpuFrontend) {
  VKVIO_REQUIRE_VULKAN();
  gpu::ContextOptions options = gpu::test::test_context_options();
  options.device = "no such gpu";
  try {
    VulkanFrontend frontend(FrontendConfig{}, vkvio::test::euroc_ds_calibration(), options);
    FAIL() << "the frontend was made";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("--device 'no such gpu': no device name contains it"), std::string::npos) << m;
    EXPECT_NE(m.find("`vkvio devices` lists them"), std::string::npos) << m;
    EXPECT_NE(m.find("--frontend cpu"), std::string::npos) << m;
  }
}

TEST(VulkanFrontendEnvironment, ADeviceLostDuringAFrameNamesTheFrameAndTheCpuFrontend) {
  // A lost device cannot be made on lavapipe: the frame's error is built as the frontend builds it.
  const gpu::VulkanError lost(gpu::vk_error_message("vkQueueSubmit(queue_, 1, &info, fence_)", VK_ERROR_DEVICE_LOST),
                              VK_ERROR_DEVICE_LOST);
  try {
    rethrow_frame_fault(lost, 17, 1403715274112143104);
  } catch (const gpu::VulkanError& e) {
    EXPECT_EQ(e.result(), VK_ERROR_DEVICE_LOST);
    EXPECT_EQ(
        std::string(e.what()),
        "Vulkan frontend, frame 17 (t_ns 1403715274112143104): vkQueueSubmit failed: VK_ERROR_DEVICE_LOST: the GPU "
        "device was lost (driver reset, GPU hang or the GPU went away): nothing more can run on it (the CPU frontend "
        "needs no GPU: --frontend cpu)");
  }
  const gpu::VulkanError oom(
      gpu::vk_error_message("vkAllocateMemory(device_, &allocate, nullptr, &memory_)", VK_ERROR_OUT_OF_DEVICE_MEMORY),
      VK_ERROR_OUT_OF_DEVICE_MEMORY);
  try {
    rethrow_frame_fault(oom, 0, 5);
  } catch (const gpu::VulkanError& e) {
    EXPECT_NE(
        std::string(e.what()).find("vkAllocateMemory failed: VK_ERROR_OUT_OF_DEVICE_MEMORY: the GPU is out of memory"),
        std::string::npos);
  }
}

TEST(VulkanFrontendEnvironment, AStartFaultKeepsItsVkResult) {
  try {
    rethrow_start_fault(
        gpu::VulkanError("vkCreateInstance failed: VK_ERROR_INCOMPATIBLE_DRIVER", VK_ERROR_INCOMPATIBLE_DRIVER));
  } catch (const gpu::VulkanError& e) {
    EXPECT_EQ(e.result(), VK_ERROR_INCOMPATIBLE_DRIVER);
    EXPECT_EQ(std::string(e.what()),
              "Vulkan frontend: vkCreateInstance failed: VK_ERROR_INCOMPATIBLE_DRIVER (the CPU "
              "frontend needs no GPU: --frontend cpu)");
  }
}

/// One frame of random images for `calib`'s cameras.
FrameSet random_frame(const camera::Calibration& calib) {
  FrameSet frame;
  for (std::size_t cam = 0; cam < calib.num_cameras(); ++cam) {
    frame.images.push_back(test::random_textured_image(calib.resolution[cam].x(), calib.resolution[cam].y(), 7));
  }
  return frame;
}

// 200 px cells need 2 B · 40 000 + 4 B · 16 384 candidates + 8 = 145 544 B even packed: more than
// any GPU's shared memory. The size the error names must then run.
TEST(VulkanFrontendEnvironment, CellsTooLargeForTheSharedMemoryNameACellSizeThatFits) {
  VKVIO_REQUIRE_VULKAN();
  FrontendConfig config;
  config.detection_grid_size_px = 200;
  const camera::Calibration calib = vkvio::test::euroc_ds_calibration();
  VulkanFrontend frontend(config, calib, gpu::test::test_context_options());
  std::string m;
  try {
    (void)frontend.process(random_frame(calib));
    FAIL() << "the frame was processed";
  } catch (const Error& e) {
    m = e.what();
  }
  EXPECT_NE(m.find("lacks shared memory for 200 px detection cells"), std::string::npos) << m;
  const std::string fits_tail = " px fits it; the CPU frontend needs no GPU: --frontend cpu";
  const std::size_t tail = m.find(fits_tail);
  ASSERT_NE(tail, std::string::npos) << m;
  const std::size_t number = m.rfind(' ', tail - 1) + 1;
  const int fits_px = std::stoi(m.substr(number, tail - number));
  EXPECT_GE(fits_px, 82) << "the lite preset's 82 px cells must fit (32 KiB on lavapipe, 48 KiB on NVIDIA): " << m;
  EXPECT_LT(fits_px, 200) << m;
  config.detection_grid_size_px = fits_px;
  VulkanFrontend fitting(config, calib, gpu::test::test_context_options());
  EXPECT_NO_THROW((void)fitting.process(random_frame(calib))) << fits_px << " px";
  config.detection_grid_size_px = fits_px + 1;
  VulkanFrontend one_larger(config, calib, gpu::test::test_context_options());
  EXPECT_THROW((void)one_larger.process(random_frame(calib)), Error) << fits_px + 1 << " px";
}

}  // namespace
}  // namespace vkvio::frontend::vulkan
