// SPDX-License-Identifier: BSD-3-Clause
// KB4 unprojection near the polynomial's fold θ_max, where Newton from θ = θ_d alone fails
// (regression: the Odyssey+ lens's ring 335-379 px from the principal point was refused).
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "vkvio/camera/camera_model.hpp"

namespace vkvio::camera {
namespace {

// monadofork_odysseyplus_kb4_calib.json, both cameras. d'(θ) = 0 at θ_max = 1.2589 rad (72.1°)
// for cam0, where d(θ_max) = 1.41263: fx · 1.41263 = 378.85 px from the principal point.
Eigen::VectorXd odyssey_cam0() {
  Eigen::VectorXd p(8);
  p << 268.195975920864, 268.0574654154223, 323.31709283956957, 245.75222869648525, 0.0786766526301811,
      -0.030847669265979545, 0.20850845540314142, -0.1196923005962833;
  return p;
}
Eigen::VectorXd odyssey_cam1() {
  Eigen::VectorXd p(8);
  p << 269.40740366226646, 269.8023515180134, 322.776132065183, 251.10164045580166, 0.06239234153858448,
      -0.010654168469050596, 0.19636276150943166, -0.11784770077286101;
  return p;
}

struct LensImage {
  double theta_max_rad = 0.0;  ///< where d(θ) peaks
  double radius_px = 0.0;      ///< fx · d(θ_max): the lens image's edge along +x
};

/// Found by a fine scan of d(θ), independent of the model's solver.
LensImage lens_image(const Eigen::VectorXd& p) {
  LensImage best;
  for (double t = 0.0; t < M_PI; t += 1e-5) {
    const double t2 = t * t;
    const double d = t * (1 + t2 * (p[4] + t2 * (p[5] + t2 * (p[6] + t2 * p[7]))));
    if (d * p[0] > best.radius_px) best = {t, d * p[0]};
  }
  return best;
}

template <typename Scalar>
void expect_ring_round_trips(const Eigen::VectorXd& params, double tolerance_px) {
  const CameraModel<Scalar> cam = CameraModel<double>(CameraType::KannalaBrandt4, params).template cast<Scalar>();
  const LensImage lens = lens_image(params);
  const double edge_px = lens.radius_px;
  ASSERT_GT(edge_px, 375.0);
  // Every 0.25 px outwards along eight azimuths, up to 0.5 px inside the lens image's edge.
  for (int a = 0; a < 8; ++a) {
    const double phi = a * M_PI / 4.0;
    for (double r = 1.0; r < edge_px - 0.5; r += 0.25) {
      const Eigen::Vector2d px_d(params[2] + r * std::cos(phi), params[3] + r * std::sin(phi) * params[1] / params[0]);
      const typename CameraModel<Scalar>::Vec2 px = px_d.cast<Scalar>();
      typename CameraModel<Scalar>::Vec3 bearing;
      ASSERT_TRUE(cam.unproject(px, bearing)) << "r " << r << " px, azimuth " << phi;
      typename CameraModel<Scalar>::Vec2 back;
      ASSERT_TRUE(cam.project(bearing, back)) << "r " << r;
      EXPECT_LT((back - px).norm(), tolerance_px) << "r " << r << " px, azimuth " << phi;
      // The ray is on the increasing branch of d(θ), not a folded one.
      const double theta = std::acos(static_cast<double>(bearing.z()) / static_cast<double>(bearing.norm()));
      EXPECT_LT(theta, lens.theta_max_rad + 1e-3) << "r " << r;
    }
  }
}

TEST(Kb4Unprojection, OdysseyPlusRingUpToTheFoldRoundTrips) {
  expect_ring_round_trips<double>(odyssey_cam0(), 1e-6);
  expect_ring_round_trips<double>(odyssey_cam1(), 1e-6);
}

TEST(Kb4Unprojection, OdysseyPlusRingRoundTripsInFloat) {
  // float: θ_d carries ~1e-7 relative error; near the fold dθ/dθ_d = 1/d'(θ) magnifies it, but the
  // round trip through d(θ) gets it back to ~1e-4 px.
  expect_ring_round_trips<float>(odyssey_cam0(), 2e-3);
}

TEST(Kb4Unprojection, PixelsBeyondTheLensImageHaveNoRay) {
  const Eigen::VectorXd p = odyssey_cam0();
  const CameraModel<double> cam(CameraType::KannalaBrandt4, p);
  const double edge_px = lens_image(p).radius_px;
  Eigen::Vector3d bearing;
  for (double r = edge_px + 0.5; r < edge_px + 100.0; r += 1.0) {
    EXPECT_FALSE(cam.unproject(Eigen::Vector2d(p[2] + r, p[3]), bearing)) << "r " << r;
  }
}

TEST(Kb4Unprojection, JacobianNearTheFoldMatchesNumericDifferences) {
  const Eigen::VectorXd p = odyssey_cam0();
  const CameraModel<double> cam(CameraType::KannalaBrandt4, p);
  // 360 px out: inside the ring that Newton from θ_d could not solve (θ ≈ 64°, d' ≈ 0.37).
  const Eigen::Vector2d px(p[2] + 360.0 * std::cos(0.3), p[3] + 360.0 * std::sin(0.3));
  Eigen::Vector3d bearing;
  Eigen::Matrix<double, 3, 2> d_b_d_px;
  ASSERT_TRUE(cam.unproject(px, bearing, &d_b_d_px));
  constexpr double kStep = 1e-4;
  for (int c = 0; c < 2; ++c) {
    Eigen::Vector3d plus, minus;
    Eigen::Vector2d delta = Eigen::Vector2d::Zero();
    delta[c] = kStep;
    ASSERT_TRUE(cam.unproject(px + delta, plus));
    ASSERT_TRUE(cam.unproject(px - delta, minus));
    const Eigen::Vector3d numeric = (plus - minus) / (2 * kStep);
    EXPECT_LT((numeric - d_b_d_px.col(c)).norm(), 1e-6 * std::max(1.0, numeric.norm())) << "column " << c;
  }
}

}  // namespace
}  // namespace vkvio::camera
