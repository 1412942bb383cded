// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/pipeline/run_health.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace vkvio::pipeline {
namespace {

using odometry::FrameHealth;

constexpr int64_t kPeriodNs = 50'000'000;

/// Frames at 20 Hz with the given health; a pose unless dropped or not initialised.
std::vector<odometry::FrameResult> frames(const std::vector<FrameHealth>& health) {
  std::vector<odometry::FrameResult> results;
  for (std::size_t i = 0; i < health.size(); ++i) {
    odometry::FrameResult r;
    r.frame_index = i;
    r.t_ns = static_cast<int64_t>(i) * kPeriodNs;
    r.health = health[i];
    if (health[i] == FrameHealth::Lost) r.health_reason = "no landmarks";
    if (health[i] != FrameHealth::Dropped && health[i] != FrameHealth::NotInitialised) r.pose = backend::PoseEstimate{};
    results.push_back(r);
  }
  return results;
}

std::vector<FrameHealth> run_of(std::size_t ok_before, std::size_t lost, std::size_t ok_after,
                                FrameHealth middle = FrameHealth::Lost) {
  std::vector<FrameHealth> h(ok_before, FrameHealth::Ok);
  h.insert(h.end(), lost, middle);
  h.insert(h.end(), ok_after, FrameHealth::Ok);
  return h;
}

TEST(RunHealth, AShortLossPasses) {
  const RunHealth h = summarize_health(frames(run_of(10, 5, 10)), 1.0);
  EXPECT_FALSE(h.vision_failed) << h.failure;
  EXPECT_EQ(h.frames_per_state.at("ok"), 20u);
  EXPECT_EQ(h.frames_per_state.at("lost"), 5u);
  EXPECT_EQ(h.reasons_per_state.at("lost").at("no landmarks"), 5u);
  EXPECT_NEAR(h.longest_vision_gap_s, 0.3, 1e-9);  // frame 9 to frame 15
  EXPECT_EQ(h.segments, 1);
}

TEST(RunHealth, MoreThanTheLimitWithoutVisionFailsWithTheSpan) {
  const RunHealth h = summarize_health(frames(run_of(10, 30, 10)), 1.0);
  EXPECT_TRUE(h.vision_failed);
  EXPECT_NEAR(h.longest_vision_gap_s, 1.55, 1e-9);
  EXPECT_EQ(h.vision_gap_from_t_ns, 9 * kPeriodNs);
  EXPECT_EQ(h.vision_gap_to_t_ns, 40 * kPeriodNs);
  EXPECT_NE(h.failure.find("vision contributed nothing for 1.55 s"), std::string::npos) << h.failure;
}

TEST(RunHealth, DroppedFramesAtTheEndCountAsTimeWithoutVision) {
  const RunHealth h = summarize_health(frames(run_of(10, 30, 0, FrameHealth::Dropped)), 1.0);
  EXPECT_TRUE(h.vision_failed);
  EXPECT_NEAR(h.longest_vision_gap_s, 1.5, 1e-9);
}

TEST(RunHealth, NoPoseOrOnlyImuPosesFail) {
  RunHealth h = summarize_health(frames(std::vector<FrameHealth>(5, FrameHealth::Dropped)), 1.0);
  EXPECT_TRUE(h.vision_failed);
  EXPECT_EQ(h.failure, "no frame of 5 got a pose");
  h = summarize_health(frames(std::vector<FrameHealth>(5, FrameHealth::Lost)), 1.0);
  EXPECT_TRUE(h.vision_failed);
  EXPECT_NE(h.failure.find("every pose is IMU-only"), std::string::npos) << h.failure;
}

TEST(RunHealth, TheStartHasItsOwnLongerLimit) {
  std::vector<FrameHealth> h(30, FrameHealth::NotInitialised);  // 1.5 s before vision starts
  h.insert(h.end(), 10, FrameHealth::Ok);
  RunHealth health = summarize_health(frames(h), 1.0, 5.0);
  EXPECT_FALSE(health.vision_failed) << health.failure;
  EXPECT_NEAR(health.vision_start_s, 1.5, 1e-9);
  health = summarize_health(frames(h), 1.0, 1.0);
  EXPECT_TRUE(health.vision_failed);
  EXPECT_NE(health.failure.find("vision contributed nothing for the first 1.50 s"), std::string::npos)
      << health.failure;
}

TEST(RunHealth, DegradedFramesCountAsVision) {
  const RunHealth h = summarize_health(frames(run_of(2, 40, 2, FrameHealth::Degraded)), 1.0);
  EXPECT_FALSE(h.vision_failed);
  EXPECT_EQ(format_health_line(h).rfind(
                "health: 4 ok, 40 degraded, 0 lost, 0 not_initialised, 0 dropped; 1 segment; vision from 0.00 s", 0),
            0u)
      << format_health_line(h);
}

}  // namespace
}  // namespace vkvio::pipeline
