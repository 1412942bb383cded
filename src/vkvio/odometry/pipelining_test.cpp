// SPDX-License-Identifier: BSD-3-Clause
// Threaded pipelining: frame k+1's frontend runs while frame k's backend does, and takes the
// prediction of the newest state the backend has; with wait_for_prediction it waits for frame k's
// backend instead and gets exactly the synchronous mode's predictions and depth guesses.
#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <memory>
#include <mutex>
#include <vector>

#include "scripted_pipeline.hpp"
#include "vkvio/odometry/odometry.hpp"

namespace vkvio::odometry {
namespace {

using namespace scripted;  // NOLINT: the scripted stages are what these tests are about

constexpr std::size_t kFrames = 16;

/// The threaded harness as `vkvio run` plays a recording as fast as possible.
Harness threaded(bool wait_for_prediction) {
  Harness h(false);
  h.config.max_frames_in_flight = 2;
  h.config.wait_for_prediction = wait_for_prediction;
  return h;
}

TEST(Pipelining, TheNextFramesFrontendRunsWhileTheBackendWorksOnAFrame) {
  // The backend holds each frame until the frontend has started the next one (or 10 s pass): a
  // pipeline that runs them one after the other would keep it waiting every frame.
  struct Meeting {
    std::mutex mutex;
    std::condition_variable started;
    std::size_t newest_started = 0;
    std::vector<std::size_t> missed;  ///< frames whose backend ran alone
  };
  auto meeting = std::make_shared<Meeting>();
  Harness h = threaded(false);
  h.fe->on_start = [meeting](std::size_t frame) {
    {
      std::lock_guard lock(meeting->mutex);
      meeting->newest_started = std::max(meeting->newest_started, frame);
    }
    meeting->started.notify_all();
  };
  h.be->on_frame = [meeting](std::size_t frame) {
    if (frame + 1 >= kFrames) return;
    std::unique_lock lock(meeting->mutex);
    if (!meeting->started.wait_for(lock, std::chrono::seconds(10),
                                   [&] { return meeting->newest_started >= frame + 1; })) {
      meeting->missed.push_back(frame);
    }
  };
  auto odo = h.make();
  const auto results = play(*odo, kFrames, regular_imu(kStart, kEnd));
  ASSERT_EQ(results.size(), kFrames);
  EXPECT_TRUE(meeting->missed.empty()) << meeting->missed.size() << " frames, the first #" << meeting->missed.front();
  EXPECT_TRUE(results.back().pose.has_value());
}

TEST(Pipelining, WaitingGivesTheSynchronousPredictionsAndDepthGuesses) {
  std::vector<std::vector<int64_t>> predicted_from;
  std::vector<std::vector<double>> depths;
  std::vector<std::vector<FrameResult>> runs;
  for (const bool sync : {true, false}) {
    Harness h = sync ? Harness(true) : threaded(true);
    h.be->sleep_ms = 3;  // a backend slower than the frontend: not waiting would predict from older states
    auto odo = h.make();
    runs.push_back(play(*odo, kFrames, regular_imu(kStart, kEnd)));
    predicted_from.push_back(h.fe->predicted_from);
    depths.push_back(h.fe->depth_guesses_m);
  }
  // Frame k is predicted from frame k-1 (the scripted estimator predicts the ids it is given, and
  // those of frame k-1 are k-1); frame 0 has nothing to predict from.
  ASSERT_EQ(predicted_from[0].size(), kFrames);
  for (std::size_t k = 0; k < kFrames; ++k) EXPECT_EQ(predicted_from[0][k], static_cast<int64_t>(k) - 1) << k;
  EXPECT_EQ(predicted_from[1], predicted_from[0]);
  EXPECT_EQ(depths[1], depths[0]);
  for (std::size_t k = 1; k < kFrames; ++k) {
    EXPECT_EQ(runs[1][k].used_prediction, runs[0][k].used_prediction) << k;
    EXPECT_EQ(runs[1][k].pose->T_world_imu.translation(), runs[0][k].pose->T_world_imu.translation()) << k;
  }
}

TEST(Pipelining, NotWaitingEachFrameIsPredictedFromTheNewestStateTheBackendHas) {
  // A backend far slower than the frontend: when frame k+1 starts, frame k is in the backend, and
  // the newest state is frame k-1's. The backend makes that prediction as it finishes frame k-1,
  // because the producer announced frame k+1 before waiting for room in the pipeline.
  Harness h = threaded(false);
  h.be->sleep_ms = 10;
  auto odo = h.make();
  const auto results = play(*odo, kFrames, regular_imu(kStart, kEnd));
  ASSERT_EQ(results.size(), kFrames);
  const std::vector<int64_t>& from = h.fe->predicted_from;
  ASSERT_EQ(from.size(), kFrames);
  std::size_t two_back = 0, none = 0;
  for (std::size_t k = 2; k < kFrames; ++k) {
    const auto frame = static_cast<int64_t>(k);
    EXPECT_TRUE(from[k] == -1 || from[k] == frame - 1 || from[k] == frame - 2) << k << ": from " << from[k];
    two_back += from[k] == frame - 2 ? 1 : 0;
    none += from[k] == -1 ? 1 : 0;
  }
  // A loaded machine may hold the producer past the backend's frame now and then; without the
  // early announcement no frame here gets one.
  EXPECT_LE(none, 2u);
  EXPECT_GE(two_back, kFrames - 5);
}

}  // namespace
}  // namespace vkvio::odometry
