// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/eval/association.hpp"

#include <gtest/gtest.h>

#include "vkvio/core/error.hpp"

namespace vkvio::eval {
namespace {

io::Trajectory trajectory(std::initializer_list<io::StampedPose> poses,
                          io::TrajectoryTimeBase base = io::TrajectoryTimeBase::Nanoseconds) {
  return {std::vector<io::StampedPose>(poses), base};
}
io::StampedPose at(int64_t t_ns, double x, double yaw_rad = 0.0) {
  return {t_ns, SE3d(SO3d::exp(Eigen::Vector3d(0, 0, yaw_rad)), Eigen::Vector3d(x, 0, 0))};
}

TEST(InterpolatePose, PositionsLinearRotationsSlerp) {
  const io::StampedPose a{0, SE3d(SO3d(), Eigen::Vector3d(0, 0, 0))};
  const io::StampedPose b{100, SE3d(SO3d::exp(Eigen::Vector3d(0, 0, 1.2)), Eigen::Vector3d(4, -8, 2))};
  const SE3d T = interpolate_pose(a, b, 25);
  EXPECT_LT((T.translation() - Eigen::Vector3d(1, -2, 0.5)).norm(), 1e-15);
  EXPECT_LT((T.so3().log() - Eigen::Vector3d(0, 0, 0.3)).norm(), 1e-12);  // a quarter of the angle
  EXPECT_LT((interpolate_pose(a, b, 0).translation()).norm(), 1e-15);
}

TEST(InterpolatePose, TakesTheShorterArcForOppositeQuaternionSigns) {
  const Eigen::Quaterniond q(SO3d::exp(Eigen::Vector3d(0.4, 0, 0)).unit_quaternion());
  const io::StampedPose a{0, SE3d(SO3d(q), Eigen::Vector3d::Zero())};
  const io::StampedPose b{10, SE3d(SO3d(Eigen::Quaterniond(-q.w(), -q.x(), -q.y(), -q.z())), Eigen::Vector3d::Zero())};
  // Same rotation with both signs: the midpoint is that rotation, not a half-turn away.
  EXPECT_LT((interpolate_pose(a, b, 5).so3().log() - Eigen::Vector3d(0.4, 0, 0)).norm(), 1e-12);
}

TEST(Associate, SkipsOutsideSpanAndAcrossLongGaps) {
  constexpr int64_t ms = 1'000'000;
  // GT at 0, 100, 200 ms, then a 300 ms gap to 500 ms.
  const auto gt = trajectory({at(0, 0), at(100 * ms, 1), at(200 * ms, 2), at(500 * ms, 5)});
  const auto est =
      trajectory({at(-1 * ms, 0), at(0, 0), at(150 * ms, 1.5), at(300 * ms, 3), at(500 * ms, 5), at(600 * ms, 6)});
  const AssociatedPoses pairs = associate(est, gt);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs.estimate_index, (std::vector<std::size_t>{1, 2}));
  EXPECT_NEAR(pairs.T_world_gt[1].translation().x(), 1.5, 1e-15);
  // −1 ms (before), 500 ms (= the last sample: no j+1), 600 ms (after).
  EXPECT_EQ(pairs.skipped_outside, 3u);
  EXPECT_EQ(pairs.skipped_gap, 1u);  // 300 ms inside the 300 ms gap
  // A wider limit takes the gap sample.
  EXPECT_EQ(associate(est, gt, 400 * ms).size(), 3u);
}

TEST(Associate, GapOfExactly110MsIsInterpolated) {
  constexpr int64_t ms = 1'000'000;
  const auto gt = trajectory({at(0, 0), at(110 * ms, 1.1)});
  EXPECT_EQ(associate(trajectory({at(55 * ms, 0)}), gt).size(), 1u);
  const auto gt_long = trajectory({at(0, 0), at(110 * ms + 1, 1.1)});
  EXPECT_EQ(associate(trajectory({at(55 * ms, 0)}), gt_long).skipped_gap, 1u);
}

TEST(Associate, FrameIndexTrajectoriesPairByIndex) {
  using io::TrajectoryTimeBase;
  const auto gt = trajectory({at(0, 0), at(1, 1), at(2, 2)}, TrajectoryTimeBase::FrameIndex);
  const auto est = trajectory({at(1, 10), at(2, 20), at(3, 30)}, TrajectoryTimeBase::FrameIndex);
  const AssociatedPoses pairs = associate(est, gt);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs.T_world_gt[0].translation().x(), 1.0);
  EXPECT_EQ(pairs.skipped_outside, 1u);
  EXPECT_THROW((void)associate(trajectory({at(1, 0)}), gt), Error);  // mixed time bases
}

TEST(Associate, RejectsUnorderedTrajectories) {
  const auto gt = trajectory({at(0, 0), at(100, 1)});
  try {
    (void)associate(trajectory({at(50, 0), at(40, 0)}), gt);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("estimated trajectory: pose 1 has t_ns 40 <= previous 50"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW((void)associate(gt, trajectory({at(100, 0), at(100, 1)})), Error);
}

}  // namespace
}  // namespace vkvio::eval
