// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/gpu/buffer.hpp"
#include "vkvio/core/error.hpp"

#include <gtest/gtest.h>

#include <numeric>
#include <vector>

#include "vkvio/gpu/command_recorder.hpp"
#include "vkvio/gpu/gpu_test_support.hpp"

namespace vkvio::gpu {
namespace {

TEST(Buffer, UploadDeviceReadbackRoundTripKeepsEveryByte) {
  VKVIO_REQUIRE_VULKAN();
  auto context = test::make_test_context();
  constexpr std::size_t kWords = 100003;  // odd size: no power-of-two luck
  Buffer upload(*context, kWords * 4, MemoryDomain::Upload, "upload");
  Buffer device(*context, kWords * 4, MemoryDomain::DeviceLocal, "device");
  Buffer readback(*context, kWords * 4, MemoryDomain::Readback, "readback");
  EXPECT_TRUE(device.mapped().empty());
  ASSERT_EQ(upload.mapped_as<uint32_t>().size(), kWords);
  auto source = upload.mapped_as<uint32_t>();
  for (std::size_t i = 0; i < kWords; ++i) source[i] = static_cast<uint32_t>(i * 2654435761u);

  CommandRecorder recorder(*context);
  recorder.begin();
  recorder.copy(upload, device, kWords * 4);
  test::finish_with_readback(recorder, device, readback, kWords * 4);
  auto result = readback.mapped_as<uint32_t>();
  for (std::size_t i = 0; i < kWords; ++i) ASSERT_EQ(result[i], source[i]) << "word " << i;
  EXPECT_EQ(context->validation_message_count(), 0);
}

TEST(Buffer, MovedFromBufferOwnsNothing) {
  VKVIO_REQUIRE_VULKAN();
  auto context = test::make_test_context();
  Buffer a(*context, 256, MemoryDomain::Readback, "a");
  const VkBuffer handle = a.handle();
  Buffer b = std::move(a);
  EXPECT_EQ(b.handle(), handle);
  EXPECT_EQ(a.handle(), VK_NULL_HANDLE);  // NOLINT(bugprone-use-after-move): checking the moved-from state
  EXPECT_EQ(b.mapped().size(), 256u);
  EXPECT_EQ(context->validation_message_count(), 0);
}

TEST(Context, UnknownDeviceNameIsAClearError) {
  VKVIO_REQUIRE_VULKAN();
  ContextOptions options = test::test_context_options();
  options.device = "no-such-gpu-xyz";
  try {
    Context context(options);
    FAIL() << "expected an error";
  } catch (const vkvio::Error& e) {
    EXPECT_NE(std::string(e.what()).find("no-such-gpu-xyz"), std::string::npos) << e.what();
  }
}

TEST(Context, ReportsSubgroupAndTimestampProperties) {
  VKVIO_REQUIRE_VULKAN();
  auto context = test::make_test_context();
  const DeviceInfo& info = context->info();
  EXPECT_GE(info.subgroup_size, 1u);
  EXPECT_GT(info.shared_memory_bytes, 0u);
  EXPECT_FALSE(info.name.empty());
  EXPECT_LT(info.compute_queue_family, info.queue_families.size());
}

}  // namespace
}  // namespace vkvio::gpu

namespace vkvio::gpu {
namespace {

// The zero-message assertions of every GPU test are only worth something if messages are counted.
TEST(Context, CountsValidationMessages) {
  VKVIO_REQUIRE_VULKAN();
  auto context = test::make_test_context();
  if (!context->validation_enabled()) GTEST_SKIP() << "validation disabled by VKVIO_TEST_NO_VALIDATION";
  VkBufferCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
  info.size = 0;  // invalid: VUID-VkBufferCreateInfo-size-00912
  info.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
  VkBuffer buffer = VK_NULL_HANDLE;
  if (vkCreateBuffer(context->device(), &info, nullptr, &buffer) == VK_SUCCESS && buffer != VK_NULL_HANDLE) {
    vkDestroyBuffer(context->device(), buffer, nullptr);
  }
  EXPECT_GE(context->validation_error_count(), 1);
}

}  // namespace
}  // namespace vkvio::gpu
