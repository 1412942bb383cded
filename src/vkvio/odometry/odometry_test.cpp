// SPDX-License-Identifier: BSD-3-Clause
// The pipeline's plumbing with a scripted frontend and estimator: ordering, threads, bad input.
#include "vkvio/odometry/odometry.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <fmt/core.h>

#include "scripted_pipeline.hpp"
#include "vkvio/core/error.hpp"

namespace vkvio::odometry {
namespace {

using namespace scripted;  // NOLINT: the scripted stages are what these tests are about

TEST(Odometry, ThreadedAndSynchronousGiveTheSameResultsInFrameOrder) {
  std::vector<std::vector<FrameResult>> runs;
  for (const bool sync : {true, false, true}) {
    Harness h(sync);
    auto odo = h.make();
    runs.push_back(play(*odo, 30, regular_imu(kStart, kEnd)));
    EXPECT_TRUE(h.warnings->empty()) << h.warnings->front();
    EXPECT_EQ(odo->health().state, HealthState::Tracking);
  }
  for (const auto& results : runs) {
    ASSERT_EQ(results.size(), 30u);
    for (std::size_t i = 0; i < results.size(); ++i) {
      EXPECT_EQ(results[i].frame_index, i);
      EXPECT_EQ(results[i].status, FrameStatus::Processed);
      EXPECT_EQ(results[i].pose.has_value(), i > 0);
      EXPECT_EQ(results[i].tracked_points, (std::vector<std::size_t>{1, 1}));
      EXPECT_GE(results[i].end_to_end_ms, results[i].backend_ms);
    }
  }
  // The scripted estimator's pose is a function of the IMU it received, in its order: equal bit
  // for bit means every sample arrived, once, in order, before its frame, in both modes.
  for (std::size_t i = 1; i < 30; ++i) {
    EXPECT_EQ(runs[0][i].pose->T_world_imu.translation(), runs[1][i].pose->T_world_imu.translation());
    EXPECT_EQ(runs[0][i].pose->T_world_imu.translation(), runs[2][i].pose->T_world_imu.translation());
    EXPECT_EQ(runs[0][i].is_keyframe, i % 5 == 0);
    EXPECT_EQ(runs[0][i].num_landmarks, 7);
  }
}

TEST(Odometry, SynchronousModeHandsPredictionsToTheFrontendUnlessSwitchedOff) {
  for (const bool predict : {true, false}) {
    Harness h(true);
    h.config.predict_keypoints = predict;
    auto odo = h.make();
    const auto results = play(*odo, 10, regular_imu(kStart, kEnd));
    ASSERT_EQ(h.fe->got_prediction.size(), 10u);
    // Frame 0 has no previous frame (and the estimator nothing to predict with).
    for (std::size_t i = 0; i < 10; ++i) {
      EXPECT_EQ(h.fe->got_prediction[i], predict && i >= 1) << i;
      EXPECT_EQ(results[i].used_prediction, predict && i >= 1) << i;
    }
  }
}

TEST(Odometry, TheBackendsAverageDepthReachesTheFrontend) {
  Harness h(true);
  auto odo = h.make();
  play(*odo, 6, regular_imu(kStart, kEnd));
  // Frames 0 and 1 come before the first pose; the scripted estimator's depth is 2 m.
  EXPECT_EQ(h.fe->depth_guesses_m, std::vector<double>(4, 2.0));
}

TEST(Odometry, ThreadedModeUsesPredictionsWhenTheBackendKeepsUp) {
  Harness h(false);
  h.fe->sleep_ms = 5;  // a frontend slower than the scripted backend: predictions arrive in time
  auto odo = h.make();
  const auto results = play(*odo, 20, regular_imu(kStart, kEnd));
  int used = 0;
  for (const auto& r : results) used += r.used_prediction ? 1 : 0;
  EXPECT_GT(used, 0);
}

TEST(Odometry, ImuFarAheadOfTheFramesDoesNotDeadlock) {
  // 2 kHz IMU pushed one second ahead: 2000 samples > the IMU queue's 300, while the frontend is
  // slow. The backend drains IMU while it waits for frames, so this finishes.
  Harness h(false);
  h.fe->sleep_ms = 2;
  auto odo = h.make();
  const auto imu = regular_imu(kStart, kEnd + 1'000'000'000, 500'000);
  std::size_t next_imu = 0;
  for (std::size_t i = 0; i < 20; ++i) {
    FrameSet frames = make_frames(i);
    while (next_imu < imu.size() && imu[next_imu].t_ns < frames.t_ns + 1'000'000'000) odo->push_imu(imu[next_imu++]);
    odo->push_frame_set(std::move(frames));
  }
  odo->finish();
  EXPECT_EQ(odo->take_results().size(), 20u);
}

TEST(Odometry, NonFiniteAndOutOfOrderImuSamplesAreRejectedWithTheirIndexAndTime) {
  for (const bool sync : {true, false}) {
    Harness h(sync);
    auto odo = h.make();
    auto imu = regular_imu(kStart, kEnd);
    imu[17].accel_m_s2.y() = NAN;
    const int64_t bad_t = imu[17].t_ns;
    imu.insert(imu.begin() + 30, imu[25]);  // a repeated, older sample
    const auto results = play(*odo, 20, imu);
    EXPECT_TRUE(h.warned(fmt::format("IMU sample #17 (t_ns {}) is not finite", bad_t)));
    EXPECT_TRUE(h.warned(fmt::format("IMU sample #30 (t_ns {}) is not after the previous sample", imu[30].t_ns)));
    EXPECT_EQ(odo->num_rejected_imu_samples(), 2u);
    for (std::size_t i = 1; i < results.size(); ++i) EXPECT_TRUE(results[i].pose.has_value());
  }
}

TEST(Odometry, AnImuGapIsReportedAndBridged) {
  Harness h(true);
  h.config.imu_source = "seq/mav0/imu0/data.csv";
  auto odo = h.make();
  // No IMU for 1 s between frames 5 and 25.
  std::vector<ImuSample> imu;
  for (const auto& s : regular_imu(kStart, kEnd)) {
    if (s.t_ns <= make_frames(5).t_ns || s.t_ns >= make_frames(5).t_ns + 1'000'000'000) imu.push_back(s);
  }
  const auto results = play(*odo, 40, imu);
  const int64_t last_before = make_frames(5).t_ns;
  EXPECT_TRUE(h.warned(fmt::format("IMU gap of 1.000 s in seq/mav0/imu0/data.csv: no samples from t_ns {} to {}",
                                   last_before, last_before + 1'000'000'000)));
  EXPECT_EQ(h.warnings->size(), 1u);
  ASSERT_EQ(results.size(), 40u);
  for (std::size_t i = 1; i < results.size(); ++i) {
    EXPECT_TRUE(results[i].pose.has_value()) << i;
    // No predictions for frames whose interval overlaps the gap (frames 6..25).
    EXPECT_EQ(results[i].used_prediction, i < 6 || i > 25) << i;
  }
}

TEST(Odometry, FramesWithoutFeaturesAndMissingImagesDoNotStopIt) {
  for (const bool sync : {true, false}) {
    Harness h(sync);
    h.fe->featureless_frames = {3, 4};
    auto odo = h.make();
    const auto results = play(*odo, 12, regular_imu(kStart, kEnd), [](FrameSet& f) {
      if (f.frame_index == 7) f.images[1] = Image16();  // a dropped camera-1 image
    });
    ASSERT_EQ(results.size(), 12u);
    EXPECT_EQ(results[3].status, FrameStatus::Processed);
    EXPECT_EQ(results[3].tracked_points, (std::vector<std::size_t>{0, 0}));
    EXPECT_TRUE(results[3].pose.has_value());
    EXPECT_EQ(results[7].status, FrameStatus::DroppedMissingImage);
    EXPECT_FALSE(results[7].pose.has_value());
    EXPECT_TRUE(h.warned("frame #7"));
    EXPECT_TRUE(h.warned("camera 1 has no image"));
    EXPECT_TRUE(results[8].pose.has_value());
    EXPECT_EQ(h.be->frames.load(), 11);
  }
}

TEST(Odometry, AFailingEstimatorIsResetAndStartsAgain) {
  for (const bool sync : {true, false}) {
    Harness h(sync);
    h.be->fail_at_t_ns = {make_frames(6).t_ns};
    auto odo = h.make();
    const auto results = play(*odo, 15, regular_imu(kStart, kEnd));
    EXPECT_EQ(h.be->instances.load(), 2);
    EXPECT_EQ(results[6].status, FrameStatus::BackendFailed);
    EXPECT_TRUE(h.warned("frame #6"));
    EXPECT_FALSE(results[7].pose.has_value());  // the new estimator initialises on frame 7
    EXPECT_TRUE(results[8].pose.has_value());
    EXPECT_EQ(odo->health().state, HealthState::Tracking);
  }
}

TEST(Odometry, FramesBeyondTheImuAreDropped) {
  for (const bool sync : {true, false}) {
    Harness h(sync);
    auto odo = h.make();
    const auto results = play(*odo, 10, regular_imu(kStart, make_frames(6).t_ns));
    EXPECT_TRUE(results[6].pose.has_value());
    EXPECT_EQ(results[7].status, FrameStatus::DroppedNoImu);
    EXPECT_EQ(results[9].status, FrameStatus::DroppedNoImu);
    EXPECT_TRUE(h.warned("the IMU ends before it"));
  }
}

TEST(Odometry, FramesOutOfOrderAreDropped) {
  Harness h(true);
  auto odo = h.make();
  const auto results = play(*odo, 6, regular_imu(kStart, kEnd), [](FrameSet& f) {
    if (f.frame_index == 4) f.t_ns -= 2 * kFramePeriodNs;
  });
  EXPECT_EQ(results[4].status, FrameStatus::DroppedOutOfOrder);
  EXPECT_EQ(results[5].status, FrameStatus::Processed);
}

TEST(Odometry, SkipFramesSendsEveryNthFrameToTheBackend) {
  Harness h(true);
  h.config.skip_frames = 3;
  auto odo = h.make();
  const auto results = play(*odo, 9, regular_imu(kStart, kEnd));
  for (std::size_t i = 0; i < 9; ++i) {
    EXPECT_EQ(results[i].status, i % 3 == 0 ? FrameStatus::Processed : FrameStatus::FrontendOnly) << i;
  }
  EXPECT_EQ(h.be->frames.load(), 3);
}

TEST(Odometry, AFrontendErrorStopsTheThreadsAndIsRethrown) {
  Harness h(false);
  h.fe->throw_at_frame = 3;
  auto odo = h.make();
  EXPECT_THROW(play(*odo, 30, regular_imu(kStart, kEnd)), Error);
}

TEST(Odometry, EnforceRealtimeDropsFramesTheBackendCannotKeepUpWith) {
  Harness h(false);
  h.config.backend.enforce_realtime = true;
  h.be->sleep_ms = 20;  // a backend 20x slower than the frontend builds a backlog
  auto odo = h.make();
  const auto results = play(*odo, 40, regular_imu(kStart, kEnd));
  ASSERT_EQ(results.size(), 40u);
  int dropped = 0;
  for (std::size_t i = 0; i < results.size(); ++i) {
    EXPECT_EQ(results[i].frame_index, i);
    dropped += results[i].status == FrameStatus::DroppedRealtime ? 1 : 0;
  }
  EXPECT_GT(dropped, 10);
  EXPECT_EQ(results.back().status, FrameStatus::Processed);  // the newest frame is never dropped
}

TEST(Odometry, TheInFlightLimitKeepsTheProducerFromFillingTheQueues) {
  for (const std::size_t limit : {std::size_t{0}, std::size_t{2}}) {
    Harness h(false);
    h.config.max_frames_in_flight = limit;
    h.be->sleep_ms = 3;  // a backend slower than the producer: without a limit the queues fill
    auto odo = h.make();
    const auto imu = regular_imu(kStart, kEnd);
    std::size_t next_imu = 0, published = 0, most_in_flight = 0;
    for (std::size_t i = 0; i < 30; ++i) {
      FrameSet frames = make_frames(i);
      while (next_imu < imu.size() && (next_imu == 0 || imu[next_imu - 1].t_ns < frames.t_ns)) {
        odo->push_imu(imu[next_imu++]);
      }
      odo->push_frame_set(std::move(frames));
      published += odo->take_results().size();
      most_in_flight = std::max(most_in_flight, i + 1 - published);
    }
    odo->finish();
    EXPECT_EQ(published + odo->take_results().size(), 30u);
    if (limit > 0) {
      EXPECT_LE(most_in_flight, limit);
    } else {
      EXPECT_GT(most_in_flight, 10u);  // what the limit is for: frames waiting in the queues
    }
  }
}

TEST(Odometry, EndToEndCountsFromWhenTheFrameBecameAvailable) {
  for (const bool sync : {true, false}) {
    Harness h(sync);
    auto odo = h.make();
    const auto imu = regular_imu(kStart, kEnd);
    for (const auto& s : imu) {
      if (s.t_ns <= make_frames(1).t_ns + kImuPeriodNs) odo->push_imu(s);
    }
    odo->push_frame_set(make_frames(0), std::chrono::steady_clock::now() - std::chrono::milliseconds(200));
    odo->push_frame_set(make_frames(1));
    odo->finish();
    const auto results = odo->take_results();
    ASSERT_EQ(results.size(), 2u);
    EXPECT_GE(results[0].end_to_end_ms, 200.0);  // released 200 ms ago (a late live frame)
    EXPECT_LT(results[1].end_to_end_ms, 200.0);
  }
}

TEST(Odometry, PacedThreadedPlaybackStillGetsPredictions) {
  // Frames released at their time (realtime playback): nothing is queued when the backend
  // finishes, so the frontend asks the idle backend for each frame's prediction.
  Harness h(false);
  auto odo = h.make();
  const auto imu = regular_imu(kStart, kEnd);
  std::size_t next_imu = 0;
  for (std::size_t i = 0; i < 15; ++i) {
    FrameSet frames = make_frames(i);
    while (next_imu < imu.size() && (next_imu == 0 || imu[next_imu - 1].t_ns < frames.t_ns)) {
      odo->push_imu(imu[next_imu++]);
    }
    odo->push_frame_set(std::move(frames));
    std::this_thread::sleep_for(std::chrono::milliseconds(15));
  }
  odo->finish();
  const auto results = odo->take_results();
  ASSERT_EQ(results.size(), 15u);
  int used = 0;
  for (const auto& r : results) used += r.used_prediction ? 1 : 0;
  // Frame 0 has nothing to predict from; a loaded machine may delay the odd frame past the
  // backend. Without the request there are none at all.
  EXPECT_GE(used, 10);
}

}  // namespace
}  // namespace vkvio::odometry
