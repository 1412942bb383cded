// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/reprojection.hpp"

#include <gtest/gtest.h>

#include <random>

#include "vkvio/backend/window_state.hpp"

namespace vkvio::backend {
namespace {

using Vec2 = Eigen::Vector2d;
using Vec6 = Eigen::Matrix<double, 6, 1>;

camera::CameraModel<double> pinhole() {
  Eigen::VectorXd k(4);
  k << 460.0, 455.0, 370.0, 245.0;
  return camera::CameraModel<double>(camera::CameraType::Pinhole, k);
}

camera::CameraModel<double> double_sphere() {
  // EuRoC cam0 double-sphere intrinsics (Basalt's calibration).
  Eigen::VectorXd k(6);
  k << 349.7, 349.9, 365.4, 249.4, -0.279, 0.553;
  return camera::CameraModel<double>(camera::CameraType::DoubleSphere, k);
}

struct Scene {
  ObservationGeometry<double> g;
  Vec2 u;
  double rho;
};

Scene random_scene(std::mt19937& rng) {
  std::normal_distribution<double> n(0, 1);
  const auto rvec = [&](double s) { return Eigen::Vector3d(n(rng) * s, n(rng) * s, n(rng) * s); };
  Scene s;
  s.g.T_i_c_host = SE3d(SO3d::exp(rvec(0.05)), rvec(0.05));
  s.g.T_i_c_target = SE3d(SO3d::exp(rvec(0.05)), rvec(0.05));
  s.g.T_w_i_host = SE3d(SO3d::exp(rvec(0.5)), rvec(1.0));
  // Target near the host so the point (≈ 3 m in front of the host camera) stays in view.
  s.g.T_w_i_target = s.g.T_w_i_host * SE3d(SO3d::exp(rvec(0.05)), rvec(0.2));
  s.u = Vec2(n(rng) * 0.1, n(rng) * 0.1);  // bearing near the optical axis
  s.rho = 0.3 + 0.05 * n(rng);
  return s;
}

void check_jacobians(const camera::CameraModel<double>& cam, unsigned seed) {
  std::mt19937 rng(seed);
  const double h = 1e-6;
  int checked = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const Scene s = random_scene(rng);
    const Vec2 z(300, 200);
    Vec2 r;
    ReprojectionJacobians<double> J;
    if (!reprojection_residual(s.g, cam, s.u, s.rho, z, r, &J)) continue;
    ++checked;
    for (int k = 0; k < 6; ++k) {
      Vec6 d = Vec6::Zero();
      d(k) = h;
      Scene plus = s;
      Scene minus = s;
      apply_pose_increment(plus.g.T_w_i_host, d);
      apply_pose_increment(minus.g.T_w_i_host, Vec6(-d));
      Vec2 rp;
      Vec2 rm;
      ASSERT_TRUE(reprojection_residual(plus.g, cam, s.u, s.rho, z, rp));
      ASSERT_TRUE(reprojection_residual(minus.g, cam, s.u, s.rho, z, rm));
      // Central differences: O(h²) truncation plus ~1e-10/h rounding on ~100 px values.
      EXPECT_NEAR(((rp - rm) / (2 * h) - J.d_r_d_host.col(k)).norm(), 0, 1e-3 * (1 + J.d_r_d_host.col(k).norm()))
          << "host column " << k;
      plus = s;
      minus = s;
      apply_pose_increment(plus.g.T_w_i_target, d);
      apply_pose_increment(minus.g.T_w_i_target, Vec6(-d));
      ASSERT_TRUE(reprojection_residual(plus.g, cam, s.u, s.rho, z, rp));
      ASSERT_TRUE(reprojection_residual(minus.g, cam, s.u, s.rho, z, rm));
      EXPECT_NEAR(((rp - rm) / (2 * h) - J.d_r_d_target.col(k)).norm(), 0, 1e-3 * (1 + J.d_r_d_target.col(k).norm()))
          << "target column " << k;
    }
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d d = Eigen::Vector3d::Zero();
      d(k) = h;
      Vec2 rp;
      Vec2 rm;
      ASSERT_TRUE(reprojection_residual(s.g, cam, Vec2(s.u + d.head<2>()), s.rho + d(2), z, rp));
      ASSERT_TRUE(reprojection_residual(s.g, cam, Vec2(s.u - d.head<2>()), s.rho - d(2), z, rm));
      EXPECT_NEAR(((rp - rm) / (2 * h) - J.d_r_d_landmark.col(k)).norm(), 0,
                  1e-3 * (1 + J.d_r_d_landmark.col(k).norm()))
          << "landmark column " << k;
    }
  }
  EXPECT_GE(checked, 15);
}

TEST(Reprojection, JacobiansMatchNumericalDifferencesPinhole) { check_jacobians(pinhole(), 1); }
TEST(Reprojection, JacobiansMatchNumericalDifferencesDoubleSphere) { check_jacobians(double_sphere(), 2); }

TEST(Reprojection, ResidualIsZeroForTheTruePoint) {
  const camera::CameraModel<double> cam = pinhole();
  std::mt19937 rng(3);
  const Scene s = random_scene(rng);
  // The point in the target camera, projected, is the measurement.
  const Eigen::Vector3d q = landmark_in_target(s.g, s.u, s.rho);
  Vec2 z;
  ASSERT_TRUE(cam.project(q, z));
  Vec2 r;
  ASSERT_TRUE(reprojection_residual(s.g, cam, s.u, s.rho, z, r));
  EXPECT_LT(r.norm(), 1e-9);
}

TEST(Reprojection, SameFrameObservationDoesNotDependOnThePose) {
  // Host and target in the same frame (stereo pair): moving that frame changes nothing.
  const camera::CameraModel<double> cam = pinhole();
  std::mt19937 rng(4);
  Scene s = random_scene(rng);
  s.g.T_w_i_target = s.g.T_w_i_host;
  Vec2 r0;
  ReprojectionJacobians<double> J;
  ASSERT_TRUE(reprojection_residual(s.g, cam, s.u, s.rho, Vec2(0, 0), r0, &J));
  EXPECT_LT((J.d_r_d_host + J.d_r_d_target).norm(), 1e-6 * J.d_r_d_host.norm());
}

TEST(Reprojection, FloatMatchesDouble) {
  const camera::CameraModel<double> cam = pinhole();
  std::mt19937 rng(5);
  const Scene s = random_scene(rng);
  Vec2 rd;
  ReprojectionJacobians<double> Jd;
  ASSERT_TRUE(reprojection_residual(s.g, cam, s.u, s.rho, Vec2(300, 200), rd, &Jd));
  ObservationGeometry<float> gf{s.g.T_w_i_host.cast<float>(), s.g.T_i_c_host.cast<float>(),
                                s.g.T_w_i_target.cast<float>(), s.g.T_i_c_target.cast<float>()};
  Eigen::Vector2f rf;
  ReprojectionJacobians<float> Jf;
  ASSERT_TRUE(reprojection_residual(gf, cam.cast<float>(), Eigen::Vector2f(s.u.cast<float>()),
                                    static_cast<float>(s.rho), Eigen::Vector2f(300, 200), rf, &Jf));
  EXPECT_NEAR((rf.cast<double>() - rd).norm(), 0, 1e-3);  // float: ~1e-7 relative on ~500 px
  EXPECT_NEAR((Jf.d_r_d_host.cast<double>() - Jd.d_r_d_host).norm(), 0, 1e-4 * Jd.d_r_d_host.norm());
}

}  // namespace
}  // namespace vkvio::backend
