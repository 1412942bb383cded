// SPDX-License-Identifier: BSD-3-Clause
// pipeline::run_dataset on a recording the test writes (the EuRoC rig, a static scene): stopping
// it, frames the reader cannot hand over, an IMU that does not cover the images.
#include "vkvio/pipeline/run_session.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <future>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "synthetic_recording.hpp"
#include "test_data.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/io/calibration_io.hpp"
#include "vkvio/io/dataset_reader.hpp"
#if VKVIO_WITH_VULKAN
#include "vkvio/gpu/gpu_test_support.hpp"
#endif

namespace vkvio::pipeline {
namespace {

namespace fs = std::filesystem;

/// A run that still goes after this long hangs (each takes a few seconds at most).
constexpr std::chrono::seconds kDeadline{120};

struct Outcome {
  RunResult result;
  std::vector<std::string> warnings;
};

class RunSession : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = test::make_temp_dir(::testing::UnitTest::GetInstance()->current_test_info()->name()); }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const test::SyntheticRecordingSpec& spec = {}) {
    const fs::path root = dir_ / "recording";
    test::write_synthetic_recording(root, spec);
    return root;
  }

  /// Runs under a deadline; `stop_after` results set the stop flag (0: never).
  static Outcome run(const fs::path& root, RunOptions options = {}, std::size_t stop_after = 0) {
    auto task = std::make_shared<std::packaged_task<Outcome()>>([root, options, stop_after] {
      Outcome r;
      std::mutex mutex;
      std::atomic<bool> stop{false};
      std::size_t results = 0;
      RunCallbacks callbacks;
      callbacks.on_warning = [&](const std::string& line) {
        std::lock_guard lock(mutex);
        r.warnings.push_back(line);
      };
      callbacks.on_result = [&](const odometry::FrameResult&) {
        if (stop_after > 0 && ++results >= stop_after) stop = true;
      };
      callbacks.stop = &stop;
      const auto dataset = io::open_dataset(root);
      r.result =
          run_dataset(*dataset, io::load_calibration(test::synthetic_recording_calibration()), options, callbacks);
      return r;
    });
    std::future<Outcome> done = task->get_future();
    std::thread([task] { (*task)(); }).detach();
    if (done.wait_for(kDeadline) != std::future_status::ready) {
      std::fprintf(stderr, "FAILED: run_dataset did not finish within %lld s: the pipeline hangs\n",
                   static_cast<long long>(kDeadline.count()));
      std::_Exit(1);
    }
    return done.get();
  }

  static bool warned(const Outcome& r, const std::string& needle) {
    for (const auto& w : r.warnings) {
      if (w.find(needle) != std::string::npos) return true;
    }
    return false;
  }

  fs::path dir_;
};

TEST_F(RunSession, RunsTheWholeRecordingWithPoses) {
  const Outcome r = run(write());
  EXPECT_FALSE(r.result.interrupted);
  EXPECT_EQ(r.result.frames.size(), 40u);
  EXPECT_EQ(r.result.frames_expected, 40u);
  EXPECT_GE(r.result.trajectory().size(), 39u);
  EXPECT_EQ(r.result.frontend_name, "cpu");
  EXPECT_TRUE(r.result.frontend_host_steps_ms.empty()) << "the CPU frontend does not split its time";
  for (const auto& [reason, n] : r.result.dropped_frames()) EXPECT_EQ(n, 0u) << reason;
}

#if VKVIO_WITH_VULKAN
// What the run's FE is made of comes with the result (vkvio bench --frontend-steps prints it).
TEST_F(RunSession, TheVulkanFrontendsHostStepsComeWithTheRun) {
  VKVIO_REQUIRE_VULKAN();
  RunOptions options;
  options.frontend = "vulkan";
  options.max_frames = 6;
  const Outcome r = run(write(), options);
  EXPECT_EQ(r.result.frontend_name, "vulkan");
  ASSERT_EQ(r.result.frames.size(), 6u);
  double fe_ms = 0;
  for (const odometry::FrameResult& f : r.result.frames) fe_ms += f.frontend_times.total_ms / 6.0;
  double wait_ms = -1, own_ms = -1;
  for (const auto& [name, ms] : r.result.frontend_host_steps_ms) {
    if (name == "wait") wait_ms = ms;
    if (name == "without_wait") own_ms = ms;
  }
  ASSERT_GT(wait_ms, 0.0) << "every frame waits for its fence";
  EXPECT_NEAR(wait_ms + own_ms, fe_ms, 1e-6) << "the steps are of the frames the run timed";
}
#endif

TEST_F(RunSession, AStopFlagEndsTheRunWithTheFramesSoFar) {
  test::SyntheticRecordingSpec spec;
  spec.num_frames = 200;
  const Outcome r = run(write(spec), {}, 10);
  EXPECT_TRUE(r.result.interrupted);
  EXPECT_GE(r.result.frames.size(), 10u);
  EXPECT_LT(r.result.frames.size(), 200u);
  EXPECT_EQ(r.result.frames_expected, 200u);
  for (std::size_t i = 0; i < r.result.frames.size(); ++i) EXPECT_EQ(r.result.frames[i].frame_index, i);
}

TEST_F(RunSession, ACorruptImageDropsItsFrameAndTheRunGoesOn) {
  const fs::path root = write();
  const auto dataset = io::open_dataset(root);
  const fs::path png = dataset->image_path(7, 0);
  ASSERT_FALSE(png.empty());
  fs::remove(png);
  std::ofstream(png, std::ios::binary) << "\x89PNG\r\n\x1a\n this is not an image";
  // Several decode threads: frames after the corrupt one are decoded before its error comes out.
  for (const auto& [sync, decode_threads] : {std::pair{true, 1}, std::pair{false, 1}, std::pair{false, 3}}) {
    RunOptions options;
    options.synchronous = sync;
    options.decode_threads = static_cast<std::size_t>(decode_threads);
    const Outcome r = run(root, options);
    EXPECT_EQ(r.result.reader_drops.decode_error, 1u);
    EXPECT_EQ(r.result.dropped_frames().at("decode_error"), 1u);
    ASSERT_EQ(r.result.frames.size(), 39u);
    EXPECT_EQ(r.result.frames[7].frame_index, 8u);  // frame 7 never reached the pipeline
    EXPECT_TRUE(warned(r, "frame #7")) << (r.warnings.empty() ? "" : r.warnings.front());
    EXPECT_GE(r.result.trajectory().size(), 37u);
  }
}

TEST_F(RunSession, ThreadedWaitingForEachPredictionGivesTheSynchronousTrajectoryBitForBit) {
  // With wait_for_prediction each frame's frontend gets the previous frame's prediction and depth,
  // as synchronously, and the estimator's output does not depend on when the IMU reached it; the
  // decode threads only change when frames are decoded. Not waiting, frames are predicted from an
  // older state (and when depends on the machine), so that run is only checked for its poses.
  const fs::path root = write();
  RunOptions sync_options;
  sync_options.synchronous = true;
  sync_options.decode_threads = 1;
  const Outcome reference = run(root, sync_options);
  RunOptions waiting;
  waiting.wait_for_prediction = true;
  waiting.decode_threads = 3;
  const Outcome waited = run(root, waiting);
  const auto expected = reference.result.trajectory();
  const auto got = waited.result.trajectory();
  ASSERT_GE(expected.size(), 39u);
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].t_ns, expected[i].t_ns) << i;
    EXPECT_EQ(got[i].T_world_body.translation(), expected[i].T_world_body.translation()) << i;
    EXPECT_EQ(got[i].T_world_body.unit_quaternion().coeffs(), expected[i].T_world_body.unit_quaternion().coeffs()) << i;
  }
  ASSERT_EQ(waited.result.frames.size(), reference.result.frames.size());
  std::size_t predicted = 0;
  for (std::size_t i = 0; i < waited.result.frames.size(); ++i) {
    EXPECT_EQ(waited.result.frames[i].used_prediction, reference.result.frames[i].used_prediction) << i;
    predicted += waited.result.frames[i].used_prediction ? 1 : 0;
  }
  EXPECT_GE(predicted, 10u);  // the path is exercised (18 here: the static scene starts without landmarks)
  const Outcome latest = run(root, {});
  EXPECT_EQ(latest.result.trajectory().size(), expected.size());
}

TEST_F(RunSession, AMissingImageIsCountedAsADroppedFrame) {
  const fs::path root = write();
  fs::remove(io::open_dataset(root)->image_path(9, 1));
  const Outcome r = run(root);
  EXPECT_EQ(r.result.dropped_frames().at("missing_image"), 1u);
  EXPECT_EQ(r.result.frames.size(), 39u);
}

TEST_F(RunSession, AnImuEndingBeforeTheImagesEndsWithTheFramesAfterItDropped) {
  test::SyntheticRecordingSpec spec;
  spec.imu_end_offset_ns = -30 * spec.frame_period_ns;  // ends at frame 9
  const fs::path root = write(spec);
  for (const bool sync : {true, false}) {
    RunOptions options;
    options.synchronous = sync;
    const Outcome r = run(root, options);
    ASSERT_EQ(r.result.frames.size(), 40u);
    EXPECT_EQ(r.result.dropped_frames().at("no_imu"), 30u);
    EXPECT_TRUE(r.result.health.vision_failed);  // 1.5 s without vision at the end
    EXPECT_TRUE(warned(r, "the IMU ends before it"));
  }
}

TEST_F(RunSession, FramesBeforeAnImuThatStartsLateAreDroppedAndCounted) {
  test::SyntheticRecordingSpec spec;
  spec.imu_start_offset_ns = 20 * spec.frame_period_ns + 1'000'000;  // starts just after frame 20
  const Outcome r = run(write(spec));
  ASSERT_EQ(r.result.frames.size(), 40u);
  EXPECT_EQ(r.result.dropped_frames().at("no_imu"), 21u);
  EXPECT_TRUE(warned(r, "the IMU starts after it"));
  EXPECT_GT(r.result.trajectory().size(), 0u);
  EXPECT_GT(r.result.health.vision_start_s, 1.0);  // the summary says how long the start went without
}

TEST_F(RunSession, ADatasetWithoutImuIsAnError) {
  test::SyntheticRecordingSpec spec;
  const fs::path root = write(spec);
  fs::remove(root / "mav0" / "imu0" / "data.csv");
  EXPECT_THROW(run(root), Error);
}

}  // namespace
}  // namespace vkvio::pipeline
