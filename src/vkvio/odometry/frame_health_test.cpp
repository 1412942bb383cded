// SPDX-License-Identifier: BSD-3-Clause
// Each frame's health, and the estimator starting again when vision stays lost.
#include "vkvio/odometry/frame_health.hpp"

#include <gtest/gtest.h>

#include <string>

#include "scripted_pipeline.hpp"
#include "vkvio/odometry/odometry.hpp"

namespace vkvio::odometry {
namespace {

using namespace scripted;  // NOLINT: the scripted stages are what these tests are about

FrameResult processed(std::vector<std::size_t> points, int landmarks, bool pose = true) {
  FrameResult r;
  r.status = FrameStatus::Processed;
  r.tracked_points = std::move(points);
  r.num_landmarks = landmarks;
  if (pose) r.pose = backend::PoseEstimate{};
  return r;
}

TEST(FrameHealth, EachStateWithItsReason) {
  const HealthConfig config;  // 15 landmarks, 20 points
  std::string why;
  const auto classify_frame = [](const FrameResult& r, const HealthConfig& c, std::string& reason) {
    return odometry::classify_frame(r, c, /*vision_started=*/true, reason);
  };
  EXPECT_EQ(classify_frame(processed({80, 70}, 120), config, why), FrameHealth::Ok);
  EXPECT_EQ(why, "");
  EXPECT_EQ(classify_frame(processed({80, 70}, 9), config, why), FrameHealth::Degraded);
  EXPECT_EQ(why, "fewer than 15 landmarks");
  EXPECT_EQ(classify_frame(processed({10, 5}, 120), config, why), FrameHealth::Degraded);
  EXPECT_EQ(why, "fewer than 20 tracked points");
  EXPECT_EQ(classify_frame(processed({80, 0}, 120), config, why), FrameHealth::Degraded);
  EXPECT_EQ(why, "camera 1 sees no points");
  EXPECT_EQ(classify_frame(processed({0, 0}, 120), config, why), FrameHealth::Lost);
  EXPECT_EQ(why, "no tracked points");
  EXPECT_EQ(classify_frame(processed({80, 70}, 0), config, why), FrameHealth::Lost);
  EXPECT_EQ(why, "no landmarks");
  EXPECT_EQ(classify_frame(processed({80, 70}, 0, false), config, why), FrameHealth::NotInitialised);
  FrameResult dropped;
  dropped.status = FrameStatus::DroppedNoImu;
  EXPECT_EQ(classify_frame(dropped, config, why), FrameHealth::Dropped);
  EXPECT_EQ(why, "no IMU");
  dropped.status = FrameStatus::BackendFailed;
  EXPECT_EQ(classify_frame(dropped, config, why), FrameHealth::Lost);
  EXPECT_STREQ(frame_health_name(FrameHealth::NotInitialised), "not_initialised");
}

TEST(FrameHealth, BeforeVisionFirstContributesNothingIsLost) {
  // A rig without stereo overlap has no landmark until it has moved: initialising, not lost.
  std::string why;
  EXPECT_EQ(classify_frame(processed({80, 70}, 0), HealthConfig{}, false, why), FrameHealth::NotInitialised);
  EXPECT_EQ(why, "no landmarks yet");
  EXPECT_EQ(classify_frame(processed({0, 0}, 0), HealthConfig{}, false, why), FrameHealth::NotInitialised);
  EXPECT_EQ(why, "no tracked points yet");
  EXPECT_EQ(classify_frame(processed({80, 70}, 120), HealthConfig{}, false, why), FrameHealth::Ok);
}

TEST(FrameHealth, NoLandmarksAtTheStartDoNotReinitialise) {
  Harness h(true);
  for (std::size_t i = 0; i < 35; ++i) h.be->no_landmark_frames.push_back(i);  // 1.75 s, then landmarks
  auto odo = h.make();
  const auto results = play(*odo, 40, regular_imu(kStart, kEnd));
  EXPECT_EQ(h.be->instances.load(), 1);
  EXPECT_EQ(results[20].health, FrameHealth::NotInitialised);
  EXPECT_EQ(results[20].health_reason, "no landmarks yet");
  EXPECT_EQ(results[36].health, FrameHealth::Degraded);
}

TEST(FrameHealth, ResultsCarryTheirState) {
  for (const bool sync : {true, false}) {
    Harness h(sync);
    h.config.health.min_landmarks = 5;       // the scripted estimator has 7
    h.config.health.min_tracked_points = 1;  // and the frontend one point per camera
    h.fe->featureless_frames = {4};
    h.be->no_landmark_frames = {7};
    auto odo = h.make();
    const auto results = play(*odo, 10, regular_imu(kStart, kEnd), [](FrameSet& f) {
      if (f.frame_index == 8) f.images[1] = Image16();
    });
    ASSERT_EQ(results.size(), 10u);
    EXPECT_EQ(results[0].health, FrameHealth::NotInitialised);
    EXPECT_EQ(results[1].health, FrameHealth::Ok);
    EXPECT_EQ(results[4].health, FrameHealth::Lost);
    EXPECT_EQ(results[4].health_reason, "no tracked points");
    EXPECT_EQ(results[7].health, FrameHealth::Lost);
    EXPECT_EQ(results[7].health_reason, "no landmarks");
    EXPECT_EQ(results[8].health, FrameHealth::Dropped);
    EXPECT_EQ(results[8].health_reason, "missing image");
    EXPECT_EQ(results[9].health, FrameHealth::Ok);
  }
}

TEST(FrameHealth, VisionLostForASecondReinitialisesTheEstimatorInANewSegment) {
  for (const bool sync : {true, false}) {
    Harness h(sync);
    // Frames 5-34 see nothing: 1.5 s at 20 Hz, longer than the 1 s limit.
    for (std::size_t i = 5; i < 35; ++i) h.fe->featureless_frames.push_back(i);
    auto odo = h.make();
    const auto results = play(*odo, 40, regular_imu(kStart, kEnd));
    ASSERT_EQ(results.size(), 40u);
    EXPECT_EQ(h.be->instances.load(), 2) << "one reset";
    EXPECT_TRUE(h.warned("vision lost for 1.000 s (no tracked points): the estimator is re-initialised"));
    // Frame 25 is 1 s after frame 5: its pose is the old estimator's; frame 26 initialises the new one.
    EXPECT_EQ(results[25].segment, 0);
    EXPECT_FALSE(results[26].pose.has_value());
    EXPECT_EQ(results[26].health, FrameHealth::NotInitialised);
    for (std::size_t i = 0; i < 26; ++i) EXPECT_EQ(results[i].segment, 0) << i;
    for (std::size_t i = 27; i < 40; ++i) {
      EXPECT_EQ(results[i].segment, 1) << i;
      EXPECT_TRUE(results[i].pose.has_value()) << i;
    }
    EXPECT_EQ(results[39].health, FrameHealth::Degraded);  // back, with the scripted frontend's 2 points
  }
}

TEST(FrameHealth, ShortLossesAndASwitchedOffLimitKeepTheEstimator) {
  for (const int64_t limit_ns : {int64_t{1'000'000'000}, int64_t{0}}) {
    Harness h(true);
    h.config.health.reinit_after_lost_ns = limit_ns;
    // 0.5 s lost with the limit on; 1.5 s with it off.
    const std::size_t last_lost = limit_ns > 0 ? 15 : 35;
    for (std::size_t i = 5; i < last_lost; ++i) h.fe->featureless_frames.push_back(i);
    auto odo = h.make();
    const auto results = play(*odo, 40, regular_imu(kStart, kEnd));
    EXPECT_EQ(h.be->instances.load(), 1);
    for (const auto& r : results) EXPECT_EQ(r.segment, 0);
  }
}

}  // namespace
}  // namespace vkvio::odometry
