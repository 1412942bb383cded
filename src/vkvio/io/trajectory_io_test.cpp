// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/trajectory_io.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "test_data.hpp"
#include "vkvio/core/error.hpp"

namespace vkvio::io {
namespace {

std::filesystem::path write_file(const std::filesystem::path& dir, const std::string& name, const std::string& text) {
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path;
}

std::vector<StampedPose> sample_poses() {
  std::vector<StampedPose> poses;
  for (int i = 0; i < 5; ++i) {
    const Eigen::Vector3d omega(0.1 * i, -0.2 + 0.05 * i, 0.3);
    poses.push_back({1403715274312143104LL + i * 50'000'000LL + 7,
                     SE3d(SO3d::exp(omega), Eigen::Vector3d(1.0 + i, -2.5 * i, 0.123456789012345 * i))});
  }
  return poses;
}

void expect_same(const std::vector<StampedPose>& a, const std::vector<StampedPose>& b, double tol) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].t_ns, b[i].t_ns) << i;
    EXPECT_LT((a[i].T_world_body.translation() - b[i].T_world_body.translation()).norm(), tol) << i;
    EXPECT_LT((a[i].T_world_body.so3().matrix() - b[i].T_world_body.so3().matrix()).norm(), tol) << i;
  }
}

class TrajectoryIo : public ::testing::Test {
 protected:
  std::filesystem::path dir_ = test::make_temp_dir("trajectory_io");
  void TearDown() override { std::filesystem::remove_all(dir_); }
};

TEST_F(TrajectoryIo, RoundTripsEveryFormatExactly) {
  const auto poses = sample_poses();
  for (const auto format : {TrajectoryFormat::Tum, TrajectoryFormat::Euroc}) {
    const auto path = dir_ / fmt::format("t_{}.txt", to_string(format));
    write_trajectory(path, poses, format);
    EXPECT_EQ(detect_trajectory_format(path), format);
    const Trajectory read = read_trajectory(path);
    EXPECT_EQ(read.time_base, TrajectoryTimeBase::Nanoseconds);
    // Shortest round-trip doubles and exact timestamps: only the quaternion → matrix step rounds.
    expect_same(read.poses, poses, 1e-14);
  }
}

TEST_F(TrajectoryIo, KittiRoundTripsWithAndWithoutTimes) {
  const auto poses = sample_poses();
  const auto path = dir_ / "kitti.txt";
  write_trajectory(path, poses, TrajectoryFormat::Kitti);
  EXPECT_EQ(detect_trajectory_format(path), TrajectoryFormat::Kitti);

  const Trajectory by_index = read_trajectory(path);
  EXPECT_EQ(by_index.time_base, TrajectoryTimeBase::FrameIndex);
  ASSERT_EQ(by_index.poses.size(), poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) EXPECT_EQ(by_index.poses[i].t_ns, static_cast<int64_t>(i));

  std::string times;
  for (const auto& p : poses) times += fmt::format("{}.{:09d}\n", p.t_ns / 1'000'000'000, p.t_ns % 1'000'000'000);
  const auto times_path = write_file(dir_, "times.txt", times);
  const Trajectory timed = read_trajectory(path, TrajectoryFormat::Auto, times_path);
  EXPECT_EQ(timed.time_base, TrajectoryTimeBase::Nanoseconds);
  expect_same(timed.poses, poses, 1e-12);
}

TEST_F(TrajectoryIo, ReadsEurocGroundTruthWithExtraColumnsAndHeader) {
  const auto path =
      write_file(dir_, "data.csv",
                 "#timestamp,p_x,p_y,p_z,q_w,q_x,q_y,q_z,v_x,v_y,v_z,bw_x,bw_y,bw_z,ba_x,ba_y,ba_z\n"
                 "1403636579758555392, 4.688319,-1.786938,0.783338,0.534108,-0.153029,-0.827383,-0.082152,"
                 "-0.027876,0.033207,0.800006,-0.003172,0.021267,0.078502,-0.025266,0.136696,0.075593\n");
  const Trajectory t = read_trajectory(path);
  ASSERT_EQ(t.poses.size(), 1u);
  EXPECT_EQ(t.poses[0].t_ns, 1403636579758555392LL);
  EXPECT_DOUBLE_EQ(t.poses[0].T_world_body.translation().x(), 4.688319);
  EXPECT_NEAR(t.poses[0].T_world_body.so3().unit_quaternion().w(), 0.534108, 1e-5);  // normalised
}

TEST_F(TrajectoryIo, ReadsHeaderWithoutHashAndTumCommentLines) {
  const auto euroc = write_file(dir_, "h.csv", "timestamp,px,py,pz,qw,qx,qy,qz\n100,1,2,3,1,0,0,0\n");
  EXPECT_EQ(read_trajectory(euroc).poses.size(), 1u);
  const auto tum = write_file(dir_, "t.txt", "# comment\n\n1.5 1 2 3 0 0 0 1\n2.000000001 1 2 3 0 0 0 1\n");
  const Trajectory t = read_trajectory(tum);
  ASSERT_EQ(t.poses.size(), 2u);
  EXPECT_EQ(t.poses[0].t_ns, 1'500'000'000LL);
  EXPECT_EQ(t.poses[1].t_ns, 2'000'000'001LL);
}

TEST(ParseSecondsToNs, IsExactWithoutExponent) {
  EXPECT_EQ(parse_seconds_to_ns("1403715274.312143104"), 1403715274312143104LL);
  EXPECT_EQ(parse_seconds_to_ns("0.5"), 500'000'000LL);
  EXPECT_EQ(parse_seconds_to_ns("-0.000000001"), -1);
  EXPECT_EQ(parse_seconds_to_ns("12"), 12'000'000'000LL);
  EXPECT_EQ(parse_seconds_to_ns(".25"), 250'000'000LL);
  EXPECT_EQ(parse_seconds_to_ns("1.0000000004"), 1'000'000'000LL);  // 10th digit rounds
  EXPECT_EQ(parse_seconds_to_ns("1.0000000005"), 1'000'000'001LL);
  EXPECT_EQ(parse_seconds_to_ns("1.5e0"), 1'500'000'000LL);
  EXPECT_FALSE(parse_seconds_to_ns("abc"));
  EXPECT_FALSE(parse_seconds_to_ns("1.2.3"));
  EXPECT_FALSE(parse_seconds_to_ns(""));
}

// Each bad input gets one line naming the file and line (and the column where there is one).
TEST_F(TrajectoryIo, BadInputsNameFileAndLine) {
  const auto expect_error = [&](const std::string& text, const std::string& fragment) {
    const auto path = write_file(dir_, "bad.txt", text);
    try {
      (void)read_trajectory(path);
      ADD_FAILURE() << "no error for: " << text;
    } catch (const Error& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(path.string()), std::string::npos) << message;
      EXPECT_NE(message.find(fragment), std::string::npos) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
  };
  expect_error("", "no poses");
  expect_error("# only a comment\n", "no poses");
  expect_error("1 2 3 4 5\n", ":1: cannot detect the trajectory format: 5");
  expect_error("1 0 0 0 0 0 0 1\n2 0 0 0 0 0 0\n", ":2: TUM line has 7 values");
  expect_error("1 0 0 x 0 0 0 1\n", ":1: column 4 (tz) = 'x' is not a finite number");
  expect_error("1 0 0 0 0 0 0 2\n", ":1: quaternion");
  expect_error("1 0 0 0 0 0 0 0\n", "has norm 0.000000");
  expect_error("100,1,2,3,1,0,0\n", ":1: EuRoC line has 7 columns");
  expect_error("100,1,2,3,1,0,0,0\nabc,1,2,3,1,0,0,0\n", ":2: timestamp 'abc'");
  expect_error("100,1,2,nan,1,0,0,0\n", "column 4 (pz)");
  // Seconds in a EuRoC (ns) file: the float fallback for "1.4e+18" must not take them as 1.4 s.
  expect_error("1403715273.262142976,1,2,3,1,0,0,0\n", ":1: timestamp '1403715273.262142976' has a fraction");
  expect_error("1 0 0 0 0 1 0 0 0 0 1 0\n2 0 0 0 0 1 0 0 0 0 1 0\n", ":2: the 3x3 block is not a rotation");
  expect_error("-1 0 0 0 0 1 0 0 0 0 1 0\n", "det = -1");
  EXPECT_THROW((void)read_trajectory(dir_ / "missing.txt"), Error);
}

TEST_F(TrajectoryIo, KittiTimesCountMustMatch) {
  const auto path = write_file(dir_, "k.txt", "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 1 0 1 0 0 0 0 1 0\n");
  const auto times = write_file(dir_, "times.txt", "0.0\n");
  try {
    (void)read_trajectory(path, TrajectoryFormat::Auto, times);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("1 times for 2 poses"), std::string::npos) << e.what();
  }
}

TEST(TrajectoryFormatNames, ParseAndReject) {
  EXPECT_EQ(parse_trajectory_format("tum"), TrajectoryFormat::Tum);
  EXPECT_EQ(parse_trajectory_format("kitti"), TrajectoryFormat::Kitti);
  EXPECT_THROW((void)parse_trajectory_format("csv"), Error);
}

TEST(TrajectoryIoRealData, ReadsRealEurocGroundTruth) {
  const Trajectory gt = read_trajectory(test::repo_data_dir() / "trajectories" / "V101_body.csv");
  EXPECT_EQ(gt.poses.size(), 2871u);  // 2872 lines minus the header
  EXPECT_EQ(gt.poses.front().t_ns, 1403715274312143104LL);
}

}  // namespace
}  // namespace vkvio::io
