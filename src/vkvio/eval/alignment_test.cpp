// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/eval/alignment.hpp"

#include <gtest/gtest.h>

#include "vkvio/core/error.hpp"

namespace vkvio::eval {
namespace {

std::vector<Eigen::Vector3d> cloud() { return {{0, 0, 0}, {1, 0, 0}, {0, 2, 0}, {0, 0, 3}, {1, 1, 1}, {-2, 0.5, 1}}; }

TEST(Alignment, Se3RecoversAKnownRigidTransform) {
  const SE3d T(SO3d::exp(Eigen::Vector3d(0.3, -1.2, 2.0)), Eigen::Vector3d(5, -3, 0.7));
  const auto p_est = cloud();
  std::vector<Eigen::Vector3d> p_gt;
  for (const auto& p : p_est) p_gt.push_back(T * p);
  const Alignment a = align_points(p_est, p_gt, AlignmentMode::Se3);
  EXPECT_LT((a.T_gt_est.so3().matrix() - T.so3().matrix()).norm(), 1e-12);
  EXPECT_LT((a.T_gt_est.translation() - T.translation()).norm(), 1e-12);
  EXPECT_EQ(a.scale, 1.0);
}

TEST(Alignment, Sim3RecoversAKnownScale) {
  const SE3d T(SO3d::exp(Eigen::Vector3d(-0.4, 0.2, 0.9)), Eigen::Vector3d(1, 2, 3));
  const double scale = 2.75;
  const auto p_est = cloud();
  std::vector<Eigen::Vector3d> p_gt;
  for (const auto& p : p_est) p_gt.push_back(scale * (T.so3() * p) + T.translation());
  const Alignment a = align_points(p_est, p_gt, AlignmentMode::Sim3);
  EXPECT_NEAR(a.scale, scale, 1e-12);
  for (std::size_t i = 0; i < p_est.size(); ++i) EXPECT_LT((a.apply(p_est[i]) - p_gt[i]).norm(), 1e-12);
  // SE(3) on the same data keeps scale 1 and cannot fit.
  EXPECT_EQ(align_points(p_est, p_gt, AlignmentMode::Se3).scale, 1.0);
}

TEST(Alignment, NeverReturnsAReflection) {
  // A mirrored cloud: the best orthogonal fit is the mirror itself (det −1); the fix keeps det +1.
  const auto p_est = cloud();
  std::vector<Eigen::Vector3d> p_gt;
  for (const auto& p : p_est) p_gt.emplace_back(p.x(), p.y(), -p.z());
  const Alignment a = align_points(p_est, p_gt, AlignmentMode::Se3);
  EXPECT_NEAR(a.T_gt_est.so3().matrix().determinant(), 1.0, 1e-12);
}

TEST(Alignment, NoneIsIdentity) {
  const auto p = cloud();
  const Alignment a = align_points(p, p, AlignmentMode::None);
  EXPECT_LT((a.apply(Eigen::Vector3d(1, 2, 3)) - Eigen::Vector3d(1, 2, 3)).norm(), 1e-15);
}

TEST(Alignment, RejectsDegenerateInput) {
  EXPECT_THROW((void)align_points({{1, 2, 3}}, {{1, 2, 3}}, AlignmentMode::Se3), Error);
  const std::vector<Eigen::Vector3d> same{{1, 1, 1}, {1, 1, 1}, {1, 1, 1}};
  const std::vector<Eigen::Vector3d> spread{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  EXPECT_THROW((void)align_points(same, spread, AlignmentMode::Sim3), Error);  // no scale is defined
  EXPECT_THROW((void)parse_alignment_mode("affine"), Error);
  EXPECT_EQ(parse_alignment_mode("sim3"), AlignmentMode::Sim3);
}

}  // namespace
}  // namespace vkvio::eval
