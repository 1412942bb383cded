// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/gpu/command_recorder.hpp"

#include <gtest/gtest.h>

#include <chrono>

#include "vkvio/gpu/buffer.hpp"
#include "vkvio/gpu/gpu_test_support.hpp"

namespace vkvio::gpu {
namespace {

// Fills a buffer on the GPU, copies it to readback memory and checks it, with the wait given.
void fill_and_check(const Context& context, CommandRecorder& recorder, uint32_t value) {
  constexpr std::size_t kWords = 4096;
  Buffer device(context, kWords * 4, MemoryDomain::DeviceLocal, "device");
  Buffer readback(context, kWords * 4, MemoryDomain::Readback, "readback");
  recorder.begin();
  recorder.fill(device, value);
  test::finish_with_readback(recorder, device, readback, kWords * 4);
  for (uint32_t word : readback.mapped_as<uint32_t>()) ASSERT_EQ(word, value);
}

TEST(CommandRecorder, SpinWaitSeesTheFinishedWorkAndFallsBackToBlocking) {
  VKVIO_REQUIRE_VULKAN();
  auto context = test::make_test_context();
  CommandRecorder recorder(*context);
  recorder.set_spin_wait(std::chrono::milliseconds(50));  // long enough for lavapipe: the spin path
  fill_and_check(*context, recorder, 0x12345678u);
  recorder.set_spin_wait(std::chrono::nanoseconds(1));  // expires at once: the blocking path
  fill_and_check(*context, recorder, 0x9abcdef0u);
  recorder.set_spin_wait(std::chrono::nanoseconds(0));
  fill_and_check(*context, recorder, 7u);
  EXPECT_EQ(context->validation_message_count(), 0);
}

}  // namespace
}  // namespace vkvio::gpu
