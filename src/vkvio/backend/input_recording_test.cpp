// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/input_recording.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "test_data.hpp"
#include "vkvio/backend/simulated_world.hpp"
#include "vkvio/core/error.hpp"

namespace vkvio::backend {
namespace {

BackendRecording small_recording() {
  BackendRecording rec;
  rec.num_cameras = 2;
  rec.ground_truth.push_back({5, SE3d(Eigen::Quaterniond(0.5, 0.5, -0.5, 0.5), Eigen::Vector3d(1, 2, 3))});
  RecordedEvent imu;
  imu.kind = RecordedEvent::Kind::Imu;
  imu.imu = {10, Eigen::Vector3d(0.1, -0.2, 0.3), Eigen::Vector3d(9.8, 0.01, -0.02)};
  rec.events.push_back(imu);
  RecordedEvent frame;
  frame.kind = RecordedEvent::Kind::Frame;
  frame.frame.t_ns = 20;
  frame.frame.frame_index = 7;
  frame.frame.cams = {{{3, Eigen::Vector2f(1.5f, 2.25f), 0.f}, {9, Eigen::Vector2f(700.f, 400.5f), 0.f}}, {}};
  rec.events.push_back(frame);
  rec.events.push_back(RecordedEvent{RecordedEvent::Kind::Reset, {}, {}});
  return rec;
}

std::filesystem::path temp_file(const std::string& name) { return test::make_temp_dir("input_recording") / name; }

TEST(InputRecording, RoundTripKeepsEveryField) {
  const BackendRecording rec = small_recording();
  const auto path = temp_file("rt.bin");
  write_recording(path, rec);
  const BackendRecording back = read_recording(path);
  ASSERT_EQ(back.num_cameras, 2);
  ASSERT_EQ(back.ground_truth.size(), 1u);
  EXPECT_EQ(back.ground_truth[0].t_ns, 5);
  EXPECT_TRUE(back.ground_truth[0].T_world_imu.matrix().isApprox(rec.ground_truth[0].T_world_imu.matrix(), 1e-15));
  ASSERT_EQ(back.events.size(), 3u);
  EXPECT_EQ(back.events[0].kind, RecordedEvent::Kind::Imu);
  EXPECT_EQ(back.events[0].imu.t_ns, 10);
  EXPECT_EQ(back.events[0].imu.gyro_rad_s, rec.events[0].imu.gyro_rad_s);
  EXPECT_EQ(back.events[0].imu.accel_m_s2, rec.events[0].imu.accel_m_s2);
  EXPECT_EQ(back.events[1].kind, RecordedEvent::Kind::Frame);
  EXPECT_EQ(back.events[1].frame.t_ns, 20);
  EXPECT_EQ(back.events[1].frame.frame_index, 7u);
  ASSERT_EQ(back.events[1].frame.cams.size(), 2u);
  ASSERT_EQ(back.events[1].frame.cams[0].size(), 2u);
  EXPECT_TRUE(back.events[1].frame.cams[1].empty());
  EXPECT_EQ(back.events[1].frame.cams[0][1].id, 9u);
  EXPECT_EQ(back.events[1].frame.cams[0][1].px, Eigen::Vector2f(700.f, 400.5f));
  EXPECT_EQ(back.events[2].kind, RecordedEvent::Kind::Reset);
  EXPECT_EQ(back.num_frames(), 1u);
}

TEST(InputRecording, TruncatedFileIsAnErrorNamingTheFile) {
  const auto path = temp_file("cut.bin");
  write_recording(path, small_recording());
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 5);
  try {
    (void)read_recording(path);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
}

TEST(InputRecording, OtherFileIsRejected) {
  const auto path = temp_file("not.bin");
  std::ofstream(path) << "this is not a recording at all";
  EXPECT_THROW((void)read_recording(path), Error);
  EXPECT_THROW((void)read_recording(temp_file("missing.bin")), Error);
}

/// Records the estimator on the simulated world through RecordingEstimator, then replays the file
/// into a fresh estimator: the poses must be the same bits (the replay is the same input).
TEST(InputRecording, ReplayGivesTheRecordedRunBitForBit) {
  SimulatedWorldConfig cfg;
  cfg.duration_s = 6.0;
  const SimulatedWorld world = make_simulated_world(cfg);
  const BackendConfig config;
  BackendRecording rec;
  rec.num_cameras = static_cast<int>(world.calib.num_cameras());
  std::vector<PoseEstimate> original;
  {
    RecordingEstimator est(make_vio_estimator(config, world.calib), rec);
    std::size_t next_imu = 0;
    for (const FrameObservations& f : world.frames) {
      while (next_imu < world.imu.size() && world.imu[next_imu].t_ns <= f.t_ns) est.add_imu(world.imu[next_imu++]);
      if (next_imu < world.imu.size()) est.add_imu(world.imu[next_imu++]);
      if (auto e = est.add_frame(f)) original.push_back(*e);
    }
  }
  ASSERT_GT(original.size(), 50u);
  const auto path = temp_file("sim.bin");
  write_recording(path, rec);
  const BackendRecording back = read_recording(path);
  std::unique_ptr<VioEstimator> est = make_vio_estimator(config, world.calib);
  std::size_t i = 0;
  for (const RecordedEvent& e : back.events) {
    ASSERT_NE(e.kind, RecordedEvent::Kind::Reset);
    if (e.kind == RecordedEvent::Kind::Imu) {
      est->add_imu(e.imu);
    } else if (auto p = est->add_frame(e.frame)) {
      ASSERT_LT(i, original.size());
      EXPECT_EQ(p->T_world_imu.matrix(), original[i].T_world_imu.matrix()) << "frame " << i;
      ++i;
    }
  }
  EXPECT_EQ(i, original.size());
}

TEST(InputRecording, SecondEstimatorOnOneRecordingMarksAReset) {
  SimulatedWorldConfig cfg;
  cfg.duration_s = 1.0;
  const SimulatedWorld world = make_simulated_world(cfg);
  BackendRecording rec;
  rec.num_cameras = 2;
  {
    RecordingEstimator first(make_vio_estimator(BackendConfig{}, world.calib), rec);
    first.add_imu(world.imu[0]);
  }
  RecordingEstimator second(make_vio_estimator(BackendConfig{}, world.calib), rec);
  second.add_imu(world.imu[1]);
  ASSERT_EQ(rec.events.size(), 3u);
  EXPECT_EQ(rec.events[0].kind, RecordedEvent::Kind::Imu);
  EXPECT_EQ(rec.events[1].kind, RecordedEvent::Kind::Reset);
  EXPECT_EQ(rec.events[2].imu.t_ns, world.imu[1].t_ns);
}

}  // namespace
}  // namespace vkvio::backend
