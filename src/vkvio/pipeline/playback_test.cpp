// SPDX-License-Identifier: BSD-3-Clause
// Realtime playback, the timing definitions, the per-frame records and the progress line.
#include "vkvio/pipeline/playback.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "vkvio/core/error.hpp"
#include "vkvio/frontend/frontend_config.hpp"
#include "vkvio/pipeline/frame_records.hpp"
#include "vkvio/pipeline/run_progress.hpp"

namespace vkvio::pipeline {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

TEST(PlaybackClock, ReleasesFramesAtTheirTimestampsScaledBySpeed) {
  PlaybackClock clock(2.0);  // twice the recorded rate: 100 ms of sensor time is 50 ms
  const int64_t t0 = 5'000'000'000;
  const auto first = clock.wait_until_due(t0);
  const auto second = clock.wait_until_due(t0 + 100'000'000);
  EXPECT_EQ(second - first, std::chrono::duration_cast<Clock::duration>(50ms));
  EXPECT_GE(Clock::now(), second);  // it slept until then
  EXPECT_EQ(clock.late_frames(), 0u);
}

TEST(PlaybackClock, ALateFrameKeepsItsDueTimeAndIsCounted) {
  PlaybackClock clock(10.0);
  const auto first = clock.wait_until_due(0);
  std::this_thread::sleep_for(30ms);
  // Due 10 ms after the first, found 20 ms late: E2E must count from when it was due.
  const auto due = clock.wait_until_due(100'000'000);
  EXPECT_EQ(due - first, std::chrono::duration_cast<Clock::duration>(10ms));
  EXPECT_EQ(clock.late_frames(), 1u);
}

TEST(PlaybackClock, AsFastAsPossibleNeverWaits) {
  PlaybackClock clock(0.0);
  const auto before = Clock::now();
  clock.wait_until_due(0);
  clock.wait_until_due(3'600'000'000'000);  // an hour of sensor time later
  EXPECT_LT(Clock::now() - before, 1s);
  EXPECT_THROW(PlaybackClock(-1.0), Error);
  EXPECT_THROW(PlaybackClock(std::nan("")), Error);
}

TEST(Playback, TheInFlightLimitAppliesOnlyAsFastAsPossibleAndThreaded) {
  odometry::OdometryConfig config;
  configure_for_playback(config, {});
  EXPECT_EQ(config.max_frames_in_flight, 2u);
  configure_for_playback(config, {.realtime_speed = 1.0});
  EXPECT_EQ(config.max_frames_in_flight, 0u);  // a live camera does not wait for room
  config.synchronous = true;
  configure_for_playback(config, {});
  EXPECT_EQ(config.max_frames_in_flight, 0u);
  // Waiting for the previous frame's backend, a second frame in the pipeline would only wait.
  config.synchronous = false;
  config.wait_for_prediction = true;
  configure_for_playback(config, {});
  EXPECT_EQ(config.max_frames_in_flight, 1u);
  EXPECT_EQ(playback_mode_name(config, {}),
            "as fast as possible, threaded, the frontend waiting for the backend, 1 frame in flight");
}

TEST(Playback, TheTimingDefinitionSaysWhatE2EMeasures) {
  odometry::OdometryConfig config;
  configure_for_playback(config, {});
  nlohmann::json d = timing_definition(config, {});
  EXPECT_EQ(d["mode"], "as fast as possible, threaded, 2 frames in flight");
  EXPECT_NE(d["e2e"].get<std::string>().find("entering the pipeline"), std::string::npos);
  EXPECT_NE(d["e2e"].get<std::string>().find("the wait for the other frame"), std::string::npos);
  const PlaybackOptions one_in_flight{.max_frames_in_flight = 1};  // vkvio run --in-flight 1
  configure_for_playback(config, one_in_flight);
  d = timing_definition(config, one_in_flight);
  EXPECT_EQ(d["mode"], "as fast as possible, threaded, 1 frame in flight");
  EXPECT_EQ(d["e2e"].get<std::string>().find("wait for the other"), std::string::npos);  // there is none
  const PlaybackOptions realtime{.realtime_speed = 0.5};
  configure_for_playback(config, realtime);
  d = timing_definition(config, realtime);
  EXPECT_EQ(d["mode"], "realtime x0.5, threaded");
  EXPECT_NE(d["e2e"].get<std::string>().find("release at its sensor timestamp"), std::string::npos);
  config.synchronous = true;
  configure_for_playback(config, {});
  EXPECT_NE(timing_definition(config, {})["e2e"].get<std::string>().find("FE + BE"), std::string::npos);
}

TEST(Playback, TheConsoleSummaryHasMeanStdAndP99OfEachTime) {
  eval::FrameRecord a, b;
  a.frontend_ms = 10;
  a.backend_ms = 20;
  a.e2e_ms = 30;
  b.frontend_ms = 12;
  b.backend_ms = std::nan("");  // a frame the backend skipped
  b.e2e_ms = std::nan("");
  const eval::RunTiming timing = eval::summarize_timing({a, b}, 1.0);
  odometry::OdometryConfig config;
  config.synchronous = true;
  const std::string text = format_timing_summary("seq", 2, 1, timing, config, {});
  EXPECT_NE(text.find("seq: 2 frames, 1 poses, 2.0 FPS; FE 11.00 ± 1.00 ms (p99 11.98), BE 20.00 ± 0.00 ms (p99 "
                      "20.00), E2E 30.00 ± 0.00 ms (p99 30.00)\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("E2E (as fast as possible, synchronous): "), std::string::npos) << text;
}

odometry::FrameResult result_with(odometry::FrameStatus status, double fe_ms, double be_ms, double e2e_ms) {
  odometry::FrameResult r;
  r.status = status;
  r.frontend_times.total_ms = fe_ms;
  r.backend_ms = be_ms;
  r.end_to_end_ms = e2e_ms;
  r.tracked_points = {5, 4};
  return r;
}

TEST(FrameRecords, BackendAndE2EOnlyForFramesTheBackendRan) {
  const std::vector<odometry::FrameResult> results{result_with(odometry::FrameStatus::Processed, 10, 20, 31),
                                                   result_with(odometry::FrameStatus::FrontendOnly, 11, 0, 12),
                                                   result_with(odometry::FrameStatus::DroppedMissingImage, 0, 0, 1),
                                                   result_with(odometry::FrameStatus::BackendFailed, 9, 5, 15)};
  const auto records = timed_records(results);
  ASSERT_EQ(records.size(), 3u);  // the dropped frame has no timing
  EXPECT_EQ(records[0].backend_ms, 20);
  EXPECT_EQ(records[0].e2e_ms, 31);
  EXPECT_EQ(records[0].tracked_points, 5);
  EXPECT_EQ(records[1].frontend_ms, 11);
  EXPECT_TRUE(std::isnan(records[1].backend_ms));
  EXPECT_TRUE(std::isnan(records[1].e2e_ms));
  EXPECT_EQ(records[2].e2e_ms, 15);
  const eval::RunTiming timing = eval::summarize_timing(records, 1.0);
  EXPECT_EQ(timing.frontend_ms.count, 3u);
  EXPECT_EQ(timing.backend_ms.count, 2u);
  EXPECT_DOUBLE_EQ(timing.e2e_ms.mean, 23.0);
}

TEST(FrameRecords, TheAppPathAppliesOpticalFlowSkipFrames) {
  // `vkvio run` and `bench` build their odometry::OdometryConfig from the loaded config file this way.
  const auto path = std::filesystem::temp_directory_path() / "vkvio_odometry_skip_frames_config.json";
  std::ofstream(path) << R"({"value0": {"config.optical_flow_skip_frames": 3}})";
  const frontend::FrontendConfig fe = frontend::load_frontend_config(path);
  std::filesystem::remove(path);
  EXPECT_EQ(odometry::OdometryConfig::from(fe, {}).skip_frames, 3);
}

std::string read_all(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string text;
  for (int c = std::fgetc(f); c != EOF; c = std::fgetc(f)) text += static_cast<char>(c);
  return text;
}

std::size_t count_lines(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

TEST(RunProgress, ALogGetsALineAfterASecondThenEveryTenSecondsAndTheLastFrame) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  const auto t0 = Clock::now();
  RunProgress progress(1000, f, /*terminal=*/false, t0);
  for (int i = 0; i < 999; ++i) {
    progress.record(result_with(odometry::FrameStatus::Processed, 10, 20, 30));
    progress.show(t0 + std::chrono::milliseconds(25 * i));  // 40 FPS for 25 s
  }
  progress.record(result_with(odometry::FrameStatus::Processed, 10, 20, 30));
  progress.show(t0 + 25s);
  progress.done();
  const std::string text = read_all(f);
  std::fclose(f);
  EXPECT_EQ(count_lines(text), 4u) << text;  // at 1 s (the run is under way), 11 s, 21 s and the end
  EXPECT_NE(text.find("progress [41/1000] 41.0 FPS"), std::string::npos) << text;
  EXPECT_NE(text.find("progress [441/1000] 40.1 FPS  FE 10.00 ms  BE 20.00 ms  0 landmarks\n"), std::string::npos)
      << text;
  EXPECT_NE(text.find("progress [1000/1000]"), std::string::npos) << text;
  EXPECT_EQ(text.find('\r'), std::string::npos);  // no terminal control in a log
}

TEST(RunProgress, AShortRunLogsNoProgressAndATerminalIsRewrittenInPlace) {
  std::FILE* log = std::tmpfile();
  const auto t0 = Clock::now();
  RunProgress quiet(3, log, false, t0);
  for (int i = 1; i <= 3; ++i) {
    quiet.record(result_with(odometry::FrameStatus::Processed, 1, 1, 2));
    quiet.show(t0 + std::chrono::milliseconds(100 * i));
  }
  EXPECT_EQ(read_all(log), "");
  std::fclose(log);

  std::FILE* tty = std::tmpfile();
  RunProgress live(100, tty, true, t0);
  for (int i = 1; i <= 100; ++i) {
    live.record(result_with(odometry::FrameStatus::FrontendOnly, 1, 0, 1));
    live.show(t0 + std::chrono::milliseconds(10 * i));  // 1 s: 5 updates + the last frame
  }
  live.done();
  const std::string text = read_all(tty);
  std::fclose(tty);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\r'), 5);
  EXPECT_EQ(count_lines(text), 1u);
  EXPECT_NE(text.find("[100/100] 100.0 FPS  FE 1.00 ms  BE 0.00 ms"), std::string::npos) << text;
}

}  // namespace
}  // namespace vkvio::pipeline
