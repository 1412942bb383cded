// SPDX-License-Identifier: BSD-3-Clause
// One property suite run on every camera model with real intrinsics (camera_model_test_fixtures.hpp):
// round trips over the whole image, analytic Jacobians against central differences, and float
// against double. The valid domain of each model: camera_model_domain_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "camera_model_test_fixtures.hpp"
#include "vkvio/camera/camera_model.hpp"

namespace vkvio::camera {
namespace {

using namespace test_fixtures;

double max_abs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

class CameraModelTest : public ::testing::TestWithParam<ModelCase> {};

TEST_P(CameraModelTest, UnprojectThenProjectIsIdentityOverTheImage) {
  const ModelCase& c = GetParam();
  const CameraModel<double> cam = make_model(c);
  int valid = 0, total = 0;
  double max_err_px = 0, max_norm_err = 0;
  for (const auto& px : image_grid(c.width, c.height, 4.0)) {
    ++total;
    Eigen::Vector3d bearing;
    if (!cam.unproject(px, bearing)) continue;
    ++valid;
    Eigen::Vector2d px2;
    ASSERT_TRUE(cam.project(bearing, px2)) << c.name << " px " << px.transpose() << " bearing " << bearing.transpose();
    max_err_px = std::max(max_err_px, (px2 - px).norm());
    // KB4 on its axis returns (m, 1) unnormalised, as Basalt; the grid never lands exactly there.
    max_norm_err = std::max(max_norm_err, std::abs(bearing.norm() - 1));
  }
  EXPECT_LT(max_err_px, 1e-6) << c.name;
  EXPECT_LT(max_norm_err, 1e-12) << c.name;
  EXPECT_GE(static_cast<double>(valid) / total, c.min_valid_fraction) << c.name << ": " << valid << "/" << total;
}

TEST_P(CameraModelTest, ValidMeansFiniteAndExactFarBeyondTheImage) {
  // Pixels up to 4 image sizes outside the image: wherever unproject says valid, the bearing is a
  // finite unit vector that projects back to the pixel; elsewhere it must say invalid.
  const ModelCase& c = GetParam();
  const CameraModel<double> cam = make_model(c);
  int valid = 0;
  for (double v = -4.0 * c.height; v <= 5.0 * c.height; v += c.height / 16.0) {
    for (double u = -4.0 * c.width; u <= 5.0 * c.width; u += c.width / 16.0) {
      const Eigen::Vector2d px(u, v);
      Eigen::Vector3d b;
      Eigen::Matrix<double, 3, 2> J;
      if (!cam.unproject(px, b, &J)) continue;
      ++valid;
      ASSERT_TRUE(b.allFinite() && J.allFinite()) << c.name << " px " << px.transpose();
      Eigen::Vector2d px2;
      ASSERT_TRUE(cam.project(b, px2)) << c.name << " px " << px.transpose();
      EXPECT_LT((px2 - px).norm(), 1e-6 * std::max(1.0, (px - Eigen::Vector2d(c.params[2], c.params[3])).norm() / 100))
          << c.name << " px " << px.transpose();
    }
  }
  EXPECT_GT(valid, 0);
}

TEST_P(CameraModelTest, FloatRoundTripWithinFloatPrecision) {
  const ModelCase& c = GetParam();
  const CameraModel<float> cam = make_model(c).cast<float>();
  double max_err_px = 0;
  for (const auto& pxd : image_grid(c.width, c.height, 16.0)) {
    const Eigen::Vector2f px = pxd.cast<float>();
    Eigen::Vector3f bearing;
    if (!cam.unproject(px, bearing)) continue;
    Eigen::Vector2f px2;
    ASSERT_TRUE(cam.project(bearing, px2)) << c.name << " px " << px.transpose();
    max_err_px = std::max(max_err_px, static_cast<double>((px2 - px).norm()));
  }
  // float: ε·|u| ≈ 1.2e-7 · 1000 px per operation, a few dozen operations, KB4/radtan8 iterate.
  EXPECT_LT(max_err_px, 5e-3) << c.name;
}

TEST_P(CameraModelTest, ProjectThenUnprojectRecoversTheBearing) {
  const ModelCase& c = GetParam();
  const CameraModel<double> cam = make_model(c);
  // Bearings from pixels well inside the image, moved to depths 0.3 … 30 m.
  for (const auto& px : image_grid(c.width, c.height, 37.0)) {
    Eigen::Vector3d b;
    if (!cam.unproject(px, b)) continue;
    for (const double depth : {0.3, 2.0, 30.0}) {
      Eigen::Vector2d px2;
      ASSERT_TRUE(cam.project(depth * b, px2));
      Eigen::Vector3d b2;
      ASSERT_TRUE(cam.unproject(px2, b2));
      EXPECT_LT((b2 - b).norm(), 1e-9) << c.name << " px " << px.transpose() << " depth " << depth;
    }
  }
}

TEST_P(CameraModelTest, PrincipalPointIsTheOpticalAxis) {
  const ModelCase& c = GetParam();
  const CameraModel<double> cam = make_model(c);
  const Eigen::Vector2d pp(c.params[2], c.params[3]);
  Eigen::Vector3d b;
  ASSERT_TRUE(cam.unproject(pp, b));
  EXPECT_LT((b - Eigen::Vector3d(0, 0, 1)).norm(), 1e-12);
  Eigen::Vector2d px;
  ASSERT_TRUE(cam.project(Eigen::Vector3d(0, 0, 2.5), px));
  EXPECT_LT((px - pp).norm(), 1e-12);
}

/// Points for Jacobian checks: bearings of a coarse pixel grid at a few depths, plus points a bit
/// off the optical axis (the KB4 and pinhole branches near r = 0).
std::vector<Eigen::Vector3d> jacobian_points(const ModelCase& c, const CameraModel<double>& cam) {
  std::vector<Eigen::Vector3d> out = {{1e-3, -2e-3, 1.0}, {0.05, 0.02, 1.5}};
  for (const auto& px : image_grid(c.width, c.height, 53.0)) {
    Eigen::Vector3d b;
    if (!cam.unproject(px, b)) continue;
    out.push_back(0.7 * b);
    out.push_back(4.0 * b);
  }
  return out;
}

TEST_P(CameraModelTest, ProjectJacobianWrtPointMatchesNumeric) {
  const ModelCase& c = GetParam();
  const CameraModel<double> cam = make_model(c);
  for (const auto& p : jacobian_points(c, cam)) {
    Eigen::Vector2d px;
    Eigen::Matrix<double, 2, 3> J;
    if (!cam.project(p, px, &J)) continue;
    Eigen::Matrix<double, 2, 3> Jn;
    const double h = 1e-6 * std::max(1.0, p.norm());
    for (int i = 0; i < 3; ++i) {
      Eigen::Vector2d plus, minus;
      cam.project(p + h * Eigen::Vector3d::Unit(i), plus);
      cam.project(p - h * Eigen::Vector3d::Unit(i), minus);
      Jn.col(i) = (plus - minus) / (2 * h);
    }
    // Central differences: truncation h²·f''' and rounding ε·|u|/h ≈ 2e-16·1e3/1e-6 ≈ 2e-7 px/m.
    EXPECT_LT(max_abs(J - Jn), 1e-6 * std::max(1.0, max_abs(Jn))) << c.name << " p " << p.transpose() << "\n"
                                                                  << J << "\n"
                                                                  << Jn;
  }
}

TEST_P(CameraModelTest, ProjectJacobianWrtParamsMatchesNumeric) {
  const ModelCase& c = GetParam();
  const CameraModel<double> cam = make_model(c);
  const Eigen::VectorXd params = cam.params();
  for (const auto& p : jacobian_points(c, cam)) {
    Eigen::Vector2d px;
    Eigen::Matrix<double, 2, Eigen::Dynamic> J;
    if (!cam.project(p, px, nullptr, &J)) continue;
    ASSERT_EQ(J.cols(), params.size());
    Eigen::MatrixXd Jn(2, params.size());
    for (Eigen::Index i = 0; i < params.size(); ++i) {
      const double h = 1e-7 * std::max(1.0, std::abs(params[i]));
      Eigen::VectorXd pp = params, pm = params;
      pp[i] += h;
      pm[i] -= h;
      Eigen::Vector2d plus, minus;
      CameraModel<double>(c.type, pp, cam.rpmax()).project(p, plus);
      CameraModel<double>(c.type, pm, cam.rpmax()).project(p, minus);
      Jn.col(i) = (plus - minus) / (2 * h);
    }
    EXPECT_LT(max_abs(J - Jn), 1e-5 * std::max(1.0, max_abs(Jn))) << c.name << " p " << p.transpose() << "\n"
                                                                  << J << "\n"
                                                                  << Jn;
  }
}

TEST_P(CameraModelTest, UnprojectJacobianMatchesNumeric) {
  const ModelCase& c = GetParam();
  const CameraModel<double> cam = make_model(c);
  for (const auto& px : image_grid(c.width, c.height, 29.0)) {
    Eigen::Vector3d b;
    Eigen::Matrix<double, 3, 2> J;
    if (!cam.unproject(px, b, &J)) continue;
    Eigen::Matrix<double, 3, 2> Jn;
    const double h = 1e-4;  // px; bearings change by ~1e-7 per step
    for (int i = 0; i < 2; ++i) {
      Eigen::Vector3d plus, minus;
      cam.unproject(px + h * Eigen::Vector2d::Unit(i), plus);
      cam.unproject(px - h * Eigen::Vector2d::Unit(i), minus);
      Jn.col(i) = (plus - minus) / (2 * h);
    }
    // |J| ≈ 1/f ≈ 2e-3; rounding ε/h ≈ 2e-12, truncation h²·|b'''| ≈ 1e-8·1e-8.
    EXPECT_LT(max_abs(J - Jn), 1e-8) << c.name << " px " << px.transpose() << "\n" << J << "\n" << Jn;
  }
}

TEST_P(CameraModelTest, FloatJacobiansAgreeWithDouble) {
  const ModelCase& c = GetParam();
  const CameraModel<double> cam = make_model(c);
  const CameraModel<float> camf = cam.cast<float>();
  for (const auto& p : jacobian_points(c, cam)) {
    Eigen::Vector2d px;
    Eigen::Matrix<double, 2, 3> J;
    Eigen::Matrix<double, 2, Eigen::Dynamic> Jp;
    if (!cam.project(p, px, &J, &Jp)) continue;
    Eigen::Vector2f pxf;
    Eigen::Matrix<float, 2, 3> Jf;
    Eigen::Matrix<float, 2, Eigen::Dynamic> Jpf;
    // The float model's on-axis threshold is ε_s(float) = 3e-3: skip points between the two.
    if (std::hypot(p.x(), p.y()) < 1e-2) continue;
    ASSERT_TRUE(camf.project(p.cast<float>(), pxf, &Jf, &Jpf));
    EXPECT_LT((pxf.cast<double>() - px).norm(), 1e-3) << c.name;
    EXPECT_LT(max_abs(Jf.cast<double>() - J), 1e-4 * std::max(1.0, max_abs(J))) << c.name;
    EXPECT_LT(max_abs(Jpf.cast<double>() - Jp), 1e-4 * std::max(1.0, max_abs(Jp))) << c.name;
  }
}

TEST_P(CameraModelTest, FloatUnprojectAgreesWithDouble) {
  const ModelCase& c = GetParam();
  const CameraModel<double> cam = make_model(c);
  const CameraModel<float> camf = cam.cast<float>();
  for (const auto& px : image_grid(c.width, c.height, 31.0)) {
    Eigen::Vector3d b;
    Eigen::Matrix<double, 3, 2> J;
    if (!cam.unproject(px, b, &J)) continue;
    Eigen::Vector3f bf;
    Eigen::Matrix<float, 3, 2> Jf;
    // Pixels right at the edge of the valid domain may fall either side in float.
    if (!camf.unproject(px.cast<float>(), bf, &Jf)) continue;
    // ‖b‖ = 1: float keeps ~1e-7 per operation, amplified by 1/d'(θ) at fisheye corners (measured
    // max 2.2e-6 rad ≈ 1e-3 px); |J| ≈ 1/f ≈ 2e-3, so 1e-6 absolute is ~5e-4 relative.
    EXPECT_LT((bf.cast<double>() - b).norm(), 5e-6) << c.name << " px " << px.transpose();
    EXPECT_LT(max_abs(Jf.cast<double>() - J), 1e-6) << c.name << " px " << px.transpose();
  }
}

INSTANTIATE_TEST_SUITE_P(RealCalibrations, CameraModelTest, ::testing::ValuesIn(model_cases()),
                         [](const ::testing::TestParamInfo<ModelCase>& param_info) { return param_info.param.name; });

}  // namespace
}  // namespace vkvio::camera
