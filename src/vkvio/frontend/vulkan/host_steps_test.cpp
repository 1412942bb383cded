// SPDX-License-Identifier: BSD-3-Clause
// The Vulkan frontend's host steps (what a pipeline's FE is made of): their means over frames, and
// that the steps of real frames account for the frame's wall time.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "vkvio/frontend/cpu/cpu_frontend.hpp"
#include "vkvio/frontend/vulkan/gpu_stage_times.hpp"
#include "vkvio/frontend/vulkan/vulkan_frontend.hpp"
#include "vkvio/frontend/vulkan/vulkan_test_support.hpp"

namespace vkvio::frontend::vulkan {
namespace {

std::map<std::string, double> by_name(const std::vector<std::pair<std::string, double>>& steps) {
  return {steps.begin(), steps.end()};
}

TEST(HostStepTotals, MeansOfEachStepOverTheFramesAdded) {
  HostStepTotals totals;
  EXPECT_TRUE(totals.means_ms().empty());
  GpuStageTimes a;
  a.host_images_ms = 0.25, a.host_wait_ms = 2.0, a.host_filter_ms = 0.5;
  GpuStageTimes b;
  b.host_images_ms = 0.75, b.host_wait_ms = 4.0;
  totals.add(a, 3.0);
  totals.add(b, 5.5);
  const auto means = totals.means_ms();
  ASSERT_EQ(means.size(), std::tuple_size_v<HostSteps>);
  EXPECT_EQ(means.front().first, "checks");
  EXPECT_EQ(means.back().first, "gpu");
  const auto m = by_name(means);
  EXPECT_DOUBLE_EQ(m.at("images"), 0.5);
  EXPECT_DOUBLE_EQ(m.at("wait"), 3.0);
  EXPECT_DOUBLE_EQ(m.at("filter"), 0.25);
  EXPECT_DOUBLE_EQ(m.at("without_wait"), 1.25);  // (3 - 2 + 5.5 - 4) / 2
  EXPECT_DOUBLE_EQ(m.at("checks"), 0.0);
}

TEST(HostStepTotals, TheFrontendsReportTheStepsOfTheirFrames) {
  VKVIO_REQUIRE_VULKAN();
  const auto calib = test::pinhole_rig(2, 320, 240);
  const auto frames = test::synthetic_frames(2, 320, 240, 4);
  const FrontendConfig config;
  VulkanFrontend vk(config, calib, gpu::test::test_context_options());
  cpu::CpuFrontend cpu(config, calib);
  EXPECT_TRUE(vk.host_step_means_ms().empty());
  double wall_ms = 0;
  for (const FrameSet& frame : frames) {
    (void)vk.process(frame);
    (void)cpu.process(frame);
    wall_ms += vk.last_times().total_ms;
  }
  wall_ms /= static_cast<double>(frames.size());
  EXPECT_TRUE(cpu.host_step_means_ms().empty()) << "the CPU frontend does not split its time";
  const auto m = by_name(vk.host_step_means_ms());
  ASSERT_EQ(m.size(), std::tuple_size_v<HostSteps>);
  EXPECT_GT(m.at("images"), 0.0) << "process() writes the images";
  EXPECT_GT(m.at("wait"), 0.0) << "every frame waits for its fence";
  EXPECT_GT(m.at("read"), 0.0);
  EXPECT_GT(m.at("gpu"), 0.0) << "timestamps are on by default";
  EXPECT_NEAR(m.at("without_wait"), wall_ms - m.at("wait"), 1e-9);
  double steps_ms = 0;
  for (const auto& [name, ms] : m) {
    EXPECT_GE(ms, 0.0) << name;
    if (name != "without_wait" && name != "gpu") steps_ms += ms;
  }
  // The steps cover the frame but for the clock reads between them (a few instructions each).
  EXPECT_LE(steps_ms, wall_ms + 1e-9);
  EXPECT_GE(steps_ms, 0.5 * wall_ms);
}

}  // namespace
}  // namespace vkvio::frontend::vulkan
