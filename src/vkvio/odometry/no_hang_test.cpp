// SPDX-License-Identifier: BSD-3-Clause
// The pipeline never hangs: every kind of dropped frame, a failing stage and an early stop end
// in every mode (synchronous, threaded with the in-flight limit, threaded without it, realtime),
// each under a deadline so that a regression fails instead of blocking the test run; a stage
// that stops moving is reported by the watchdog with what it waits for.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <future>
#include <memory>
#include <string>
#include <thread>

#include "scripted_pipeline.hpp"
#include "vkvio/odometry/odometry.hpp"

namespace vkvio::odometry {
namespace {

using namespace scripted;  // NOLINT: the scripted stages are what these tests are about

/// Far above what any case takes (well under a second each); only a hang gets near it.
constexpr std::chrono::seconds kDeadline{60};

/// Runs `body` on its own thread; a body still running after the deadline is a hang: the test
/// binary reports it and exits (the hung threads cannot be joined, so nothing else can run).
template <typename Body>
void within_deadline(const std::string& what, Body body) {
  auto task = std::make_shared<std::packaged_task<void()>>(std::move(body));
  std::future<void> done = task->get_future();
  std::thread([task] { (*task)(); }).detach();
  if (done.wait_for(kDeadline) != std::future_status::ready) {
    std::fprintf(stderr, "FAILED: %s did not finish within %lld s: the pipeline hangs\n", what.c_str(),
                 static_cast<long long>(kDeadline.count()));
    std::fflush(stderr);
    std::_Exit(1);
  }
  done.get();  // rethrows the body's failure
}

enum class Mode { Synchronous, Threaded, ThreadedWaiting, ThreadedUnlimited, Realtime };

const char* mode_name(Mode mode) {
  switch (mode) {
    case Mode::Synchronous: return "Synchronous";
    case Mode::Threaded: return "Threaded";
    case Mode::ThreadedWaiting: return "ThreadedWaiting";
    case Mode::ThreadedUnlimited: return "ThreadedUnlimited";
    case Mode::Realtime: return "Realtime";
  }
  return "?";
}

/// The harness set up as `vkvio run` sets the pipeline up in that mode.
Harness harness_for(Mode mode) {
  Harness h(mode == Mode::Synchronous);
  const bool limited = mode == Mode::Threaded || mode == Mode::ThreadedWaiting;
  h.config.max_frames_in_flight = limited ? 2 : 0;               // configure_for_playback's choice
  h.config.wait_for_prediction = mode == Mode::ThreadedWaiting;  // --prediction-wait
  h.config.backend.enforce_realtime = mode == Mode::Realtime;
  return h;
}

/// play() with the frames paced in realtime mode (a live camera: the producer never waits).
std::vector<FrameResult> play_in(Mode mode, Odometry& odo, std::size_t num_frames, const std::vector<ImuSample>& imu,
                                 const std::function<void(FrameSet&)>& edit = {}) {
  if (mode != Mode::Realtime) return play(odo, num_frames, imu, edit);
  return play(odo, num_frames, imu, [&](FrameSet& frames) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    if (edit) edit(frames);
  });
}

std::size_t count(const std::vector<FrameResult>& results, FrameStatus status) {
  std::size_t n = 0;
  for (const auto& r : results) n += r.status == status ? 1 : 0;
  return n;
}

class NoHang : public ::testing::TestWithParam<Mode> {};

TEST_P(NoHang, ImuEndingBeforeTheImagesDropsTheFramesAfterIt) {
  within_deadline("IMU ends before the images", [mode = GetParam()] {
    Harness h = harness_for(mode);
    auto odo = h.make();
    const auto results = play_in(mode, *odo, 40, regular_imu(kStart, make_frames(6).t_ns));
    ASSERT_EQ(results.size(), 40u);
    EXPECT_TRUE(results[6].pose.has_value() || results[6].status == FrameStatus::DroppedRealtime);
    for (std::size_t i = 7; i < 40; ++i) EXPECT_EQ(results[i].status, FrameStatus::DroppedNoImu) << i;
    EXPECT_TRUE(h.warned("the IMU ends before it"));
  });
}

TEST_P(NoHang, ImuWhollyBeforeTheImagesDropsEveryFrame) {
  within_deadline("IMU wholly before the images", [mode = GetParam()] {
    Harness h = harness_for(mode);
    auto odo = h.make();
    const auto results = play_in(mode, *odo, 30, regular_imu(kStart - 2'000'000'000, kStart - 1'000'000'000));
    ASSERT_EQ(results.size(), 30u);
    EXPECT_EQ(count(results, FrameStatus::DroppedNoImu), 30u);
    EXPECT_EQ(h.be->frames.load(), 0);
  });
}

TEST_P(NoHang, FramesBeforeTheImuStartsAreDroppedWithAWarning) {
  // The IMU wholly or partly after the images (a clock offset): integrating from samples that
  // all lie after a frame gave 0.26 m ATE and exit 0; such frames are dropped instead.
  within_deadline("IMU after the images", [mode = GetParam()] {
    Harness h = harness_for(mode);
    auto odo = h.make();
    const int64_t first_imu_t_ns = make_frames(10).t_ns - kImuPeriodNs / 2;
    const auto results = play_in(mode, *odo, 20, regular_imu(first_imu_t_ns, kEnd));
    ASSERT_EQ(results.size(), 20u);
    for (std::size_t i = 0; i < 10; ++i) EXPECT_EQ(results[i].status, FrameStatus::DroppedNoImu) << i;
    EXPECT_TRUE(h.warned("the IMU starts after it"));
    EXPECT_TRUE(results[19].pose.has_value());
  });
}

TEST_P(NoHang, AMissingImageDropsItsFrameOnly) {
  within_deadline("missing image", [mode = GetParam()] {
    Harness h = harness_for(mode);
    auto odo = h.make();
    const auto results = play_in(mode, *odo, 20, regular_imu(kStart, kEnd), [](FrameSet& f) {
      if (f.frame_index == 5) f.images[0] = Image16();
    });
    ASSERT_EQ(results.size(), 20u);
    EXPECT_EQ(results[5].status, FrameStatus::DroppedMissingImage);
    EXPECT_TRUE(results[19].pose.has_value());
  });
}

TEST_P(NoHang, AFrameOutOfOrderIsDroppedAndTheRestGoOn) {
  within_deadline("out of order", [mode = GetParam()] {
    Harness h = harness_for(mode);
    auto odo = h.make();
    const auto results = play_in(mode, *odo, 20, regular_imu(kStart, kEnd), [](FrameSet& f) {
      if (f.frame_index == 4) f.t_ns -= 2 * kFramePeriodNs;
    });
    ASSERT_EQ(results.size(), 20u);
    EXPECT_EQ(results[4].status, FrameStatus::DroppedOutOfOrder);
    EXPECT_TRUE(results[19].pose.has_value());
  });
}

TEST_P(NoHang, ABackendFailureResetsAndTheRunGoesOn) {
  within_deadline("backend failure", [mode = GetParam()] {
    Harness h = harness_for(mode);
    h.be->fail_at_t_ns = {make_frames(6).t_ns};
    auto odo = h.make();
    const auto results = play_in(mode, *odo, 20, regular_imu(kStart, kEnd));
    ASSERT_EQ(results.size(), 20u);
    if (mode != Mode::Realtime) {
      EXPECT_EQ(results[6].status, FrameStatus::BackendFailed);
    }
    EXPECT_TRUE(results[19].pose.has_value());
  });
}

TEST_P(NoHang, AnExceptionInTheEstimatorEndsTheRunWithIt) {
  within_deadline("estimator exception", [mode = GetParam()] {
    Harness h = harness_for(mode);
    h.be->throw_std_at_t_ns = make_frames(3).t_ns;
    h.config.backend.enforce_realtime = false;  // frame 3 must reach the estimator
    auto odo = h.make();
    EXPECT_THROW(play(*odo, 40, regular_imu(kStart, kEnd)), std::logic_error);
  });
}

TEST_P(NoHang, AnExceptionInTheFrontendEndsTheRunWithIt) {
  within_deadline("frontend exception", [mode = GetParam()] {
    Harness h = harness_for(mode);
    h.fe->throw_at_frame = 3;
    auto odo = h.make();
    EXPECT_THROW(play_in(mode, *odo, 40, regular_imu(kStart, kEnd)), Error);
  });
}

TEST_P(NoHang, RealtimeDropsOfABackendThatFellBehindEnd) {
  within_deadline("realtime drops", [mode = GetParam()] {
    Harness h = harness_for(mode);
    h.config.backend.enforce_realtime = true;
    h.be->sleep_ms = 10;
    auto odo = h.make();
    const auto results = play(*odo, 30, regular_imu(kStart, kEnd));
    ASSERT_EQ(results.size(), 30u);
    // Only a backlog gives something to drop: none behind the in-flight limit or synchronously.
    if (mode == Mode::ThreadedUnlimited || mode == Mode::Realtime) {
      EXPECT_GT(count(results, FrameStatus::DroppedRealtime), 0u);
    }
    EXPECT_EQ(results.back().status, FrameStatus::Processed);
  });
}

TEST_P(NoHang, ACallerThatStopsEarlyWithoutFinishingDoesNotBlockTheDestructor) {
  within_deadline("early stop", [mode = GetParam()] {
    Harness h = harness_for(mode);
    h.be->sleep_ms = 2;
    auto odo = h.make();
    const auto imu = regular_imu(kStart, kEnd);
    std::size_t next_imu = 0;
    for (std::size_t i = 0; i < 12; ++i) {
      FrameSet frames = make_frames(i);
      while (next_imu < imu.size() && (next_imu == 0 || imu[next_imu - 1].t_ns < frames.t_ns)) {
        odo->push_imu(imu[next_imu++]);
      }
      // Frame 11's IMU stops short of it: it waits in the backend when the caller walks away.
      if (i == 11) frames.t_ns += 1'000'000;
      odo->push_frame_set(std::move(frames));
    }
    odo.reset();  // no finish(): the destructor must end the threads
  });
}

INSTANTIATE_TEST_SUITE_P(AllModes, NoHang,
                         ::testing::Values(Mode::Synchronous, Mode::Threaded, Mode::ThreadedWaiting,
                                           Mode::ThreadedUnlimited, Mode::Realtime),
                         [](const ::testing::TestParamInfo<Mode>& param_info) { return mode_name(param_info.param); });

/// The message of the vkvio::Error that `call` throws ("" when none).
std::string error_of(const std::function<void()>& call) {
  try {
    call();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Watchdog, AStuckBackendIsAnErrorNamingItAndTheFrame) {
  within_deadline("watchdog on the backend", [] {
    Harness h(false);
    h.config.max_frames_in_flight = 2;
    h.config.watchdog_timeout = std::chrono::milliseconds(200);
    h.be->stall_at_t_ns = make_frames(2).t_ns;
    h.be->stall_ms = 1500;  // far beyond the watchdog's limit
    auto odo = h.make();
    const std::string message = error_of([&] { play(*odo, 20, regular_imu(kStart, kEnd)); });
    EXPECT_NE(message.find("pipeline watchdog: no progress for 0.2 s"), std::string::npos) << message;
    EXPECT_NE(message.find("the backend is running the estimator on frame #2"), std::string::npos) << message;
  });
}

TEST(Watchdog, AStuckFrontendIsAnErrorNamingIt) {
  within_deadline("watchdog on the frontend", [] {
    Harness h(false);
    h.config.watchdog_timeout = std::chrono::milliseconds(200);
    h.fe->stall_at_frame = 1;
    h.fe->stall_ms = 1500;
    auto odo = h.make();
    // No in-flight limit: the caller waits in finish() for the frontend.
    const std::string message = error_of([&] { play(*odo, 3, regular_imu(kStart, kEnd)); });
    EXPECT_NE(message.find("pipeline watchdog"), std::string::npos) << message;
    EXPECT_NE(message.find("the frontend is tracking frame #1"), std::string::npos) << message;
  });
}

TEST(Watchdog, ASlowButMovingPipelineIsNotAnError) {
  within_deadline("watchdog on a slow pipeline", [] {
    Harness h(false);
    h.config.max_frames_in_flight = 2;
    h.config.watchdog_timeout = std::chrono::milliseconds(300);
    h.be->sleep_ms = 60;  // every frame takes a while, but each one moves the pipeline
    auto odo = h.make();
    EXPECT_EQ(play(*odo, 10, regular_imu(kStart, kEnd)).size(), 10u);
  });
}

TEST(Watchdog, ANegativeTimeoutIsAConfigError) {
  OdometryConfig config;
  config.watchdog_timeout = std::chrono::milliseconds(-1);
  EXPECT_THROW(config.validate(), Error);
}

}  // namespace
}  // namespace vkvio::odometry
