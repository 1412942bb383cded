// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/gpu/compute_pipeline.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "vkvio/core/error.hpp"
#include "vkvio/gpu/buffer.hpp"
#include "vkvio/gpu/command_recorder.hpp"
#include "vkvio/gpu/gpu_test_support.hpp"
#include "vkvio/gpu/timestamp_queries.hpp"

namespace vkvio::shaders {
gpu::SpirvBlob add_one();
}

namespace vkvio::gpu {
namespace {

struct AddParams {
  uint32_t count;
  uint32_t increment;
};

TEST(ComputePipeline, AddKernelChangesExactlyTheFirstCountWords) {
  VKVIO_REQUIRE_VULKAN();
  auto context = test::make_test_context();
  constexpr uint32_t kWords = 1000;
  constexpr uint32_t kCount = 777;  // not a multiple of the workgroup width: the bounds check matters
  constexpr uint32_t kWidth = 64;
  ComputePipeline pipeline(*context, {shaders::add_one(), 1, sizeof(AddParams), {kWidth}});
  Buffer data(*context, kWords * 4, MemoryDomain::DeviceLocal, "data");
  Buffer upload(*context, kWords * 4, MemoryDomain::Upload, "upload");
  Buffer readback(*context, kWords * 4, MemoryDomain::Readback, "readback");
  DescriptorSet set(*context, pipeline, {data});
  TimestampQueries timestamps(*context, 2);
  auto in = upload.mapped_as<uint32_t>();
  for (uint32_t i = 0; i < kWords; ++i) in[i] = i;

  CommandRecorder recorder(*context);
  for (int frame = 0; frame < 3; ++frame) {  // re-recording the same recorder must work
    recorder.begin();
    timestamps.reset(recorder);
    timestamps.write(recorder, 0);
    recorder.copy(upload, data, kWords * 4);
    recorder.transfer_to_compute_barrier();
    recorder.dispatch(pipeline, set, AddParams{kCount, 1}, (kCount + kWidth - 1) / kWidth);
    recorder.compute_barrier();
    recorder.dispatch(pipeline, set, AddParams{kCount, 1}, (kCount + kWidth - 1) / kWidth);
    recorder.compute_to_transfer_barrier();
    recorder.copy(data, readback, kWords * 4);
    recorder.to_host_barrier();
    timestamps.write(recorder, 1);
    recorder.end();
    recorder.submit_and_wait();
    readback.invalidate();
    timestamps.fetch();
    auto out = readback.mapped_as<uint32_t>();
    for (uint32_t i = 0; i < kWords; ++i) ASSERT_EQ(out[i], i < kCount ? i + 2 : i) << "word " << i;
    EXPECT_GE(timestamps.elapsed_ms(0, 1), 0.0);
  }
  EXPECT_EQ(context->validation_message_count(), 0);
}

TEST(ComputePipeline, WrongPushConstantSizeIsAnInvariantError) {
  VKVIO_REQUIRE_VULKAN();
  auto context = test::make_test_context();
  ComputePipeline pipeline(*context, {shaders::add_one(), 1, sizeof(AddParams), {32}});
  Buffer data(*context, 64, MemoryDomain::DeviceLocal, "data");
  DescriptorSet set(*context, pipeline, {data});
  CommandRecorder recorder(*context);
  recorder.begin();
  EXPECT_THROW(recorder.dispatch(pipeline, set, uint32_t{1}, 1), vkvio::Error);
  recorder.end();
}

// A reusable recording submitted several times, its workgroup count read from a host-written
// indirect buffer at each execution (what the Vulkan frontend's pre-recorded frames rely on).
TEST(ComputePipeline, ReusableIndirectDispatchReadsTheCountAtEachSubmit) {
  VKVIO_REQUIRE_VULKAN();
  auto context = test::make_test_context();
  constexpr uint32_t kWords = 1024;
  constexpr uint32_t kWidth = 64;
  ComputePipeline pipeline(*context, {shaders::add_one(), 1, sizeof(AddParams), {kWidth}});
  Buffer data(*context, kWords * 4, MemoryDomain::DeviceLocal, "data");
  Buffer readback(*context, kWords * 4, MemoryDomain::Readback, "readback");
  Buffer arguments(*context, sizeof(VkDispatchIndirectCommand), MemoryDomain::Upload, "indirect",
                   Buffer::kDefaultUsage | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT);
  DescriptorSet set(*context, pipeline, {data});
  CommandRecorder recorder(*context);
  recorder.begin(CommandRecorder::Usage::Reusable);
  recorder.fill(data, 0);
  recorder.transfer_to_compute_barrier();
  recorder.dispatch_indirect(pipeline, set, AddParams{kWords, 1}, arguments, 0);
  recorder.compute_to_transfer_barrier();
  recorder.copy(data, readback, kWords * 4);
  recorder.to_host_barrier();
  recorder.end();
  for (const uint32_t groups : {3u, 0u, 16u, 1u}) {
    *arguments.mapped_as<VkDispatchIndirectCommand>().data() = {groups, 1, 1};
    arguments.flush();
    recorder.submit_and_wait();
    readback.invalidate();
    const auto out = readback.mapped_as<uint32_t>();
    for (uint32_t i = 0; i < kWords; ++i)
      ASSERT_EQ(out[i], i < groups * kWidth ? 1u : 0u) << groups << " groups, word " << i;
  }
  EXPECT_EQ(context->validation_message_count(), 0);
}

}  // namespace
}  // namespace vkvio::gpu
