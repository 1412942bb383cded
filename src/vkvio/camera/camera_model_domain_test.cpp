// SPDX-License-Identifier: BSD-3-Clause
// Where each camera model is valid (points behind the camera, pixels beyond the image circle or
// rpmax), two models of one lens against each other, model names and construction.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "camera_model_test_fixtures.hpp"
#include "vkvio/camera/camera_model.hpp"
#include "vkvio/core/error.hpp"

namespace vkvio::camera {
namespace {

using namespace test_fixtures;

TEST(CameraModelDomain, PinholeRejectsPointsAtOrBehindTheCameraPlane) {
  const auto cam = make_model(find_case("kitti_pinhole"));
  Eigen::Vector2d px;
  EXPECT_FALSE(cam.project({0.1, 0.1, 0.0}, px));
  EXPECT_FALSE(cam.project({0.1, 0.1, -1.0}, px));
  EXPECT_FALSE(cam.project({0.1, 0.1, 5e-6}, px));  // below ε_s = 1e-5
  EXPECT_TRUE(cam.project({0.1, 0.1, 2e-5}, px));
  const auto camf = cam.cast<float>();
  Eigen::Vector2f pxf;
  EXPECT_FALSE(camf.project({0.f, 0.f, 3e-3f}, pxf));  // float ε_s = 3.16e-3
  EXPECT_TRUE(camf.project({0.f, 0.f, 3.2e-3f}, pxf));
}

TEST(CameraModelDomain, SphereModelsRejectPointsBehindTheCamera) {
  for (const char* name : {"euroc_ds_cam0", "tumvi_ds_cam0", "euroc_eucm_cam0", "tumvi_eucm_cam0", "euroc_ucm_cam0"}) {
    const auto cam = make_model(find_case(name));
    Eigen::Vector2d px;
    EXPECT_FALSE(cam.project({0.0, 0.0, -1.0}, px)) << name;
    EXPECT_FALSE(cam.project({0.1, -0.2, -1.0}, px)) << name;
    // 90° off the axis is inside all these fisheye models' domain (z > −wρ with w > 0).
    EXPECT_TRUE(cam.project({1.0, 0.0, 0.0}, px)) << name;
    EXPECT_TRUE(cam.project({0.0, 0.0, 1.0}, px)) << name;
  }
}

TEST(CameraModelDomain, SphereModelsRejectPixelsBeyondTheirImageCircle) {
  // α > 0.5: unprojection is undefined for r² ≥ 1/(2α−1) (DS), 1/((2α−1)β) (EUCM).
  for (const char* name : {"euroc_ds_cam0", "euroc_eucm_cam0", "euroc_ucm_cam0"}) {
    const ModelCase c = find_case(name);
    const auto cam = make_model(c);
    Eigen::Vector3d b;
    EXPECT_FALSE(cam.unproject({c.params[2] + 20 * c.params[0], c.params[3]}, b)) << name;
    EXPECT_TRUE(cam.unproject({c.params[2] + 0.5 * c.params[0], c.params[3]}, b)) << name;
  }
}

TEST(CameraModelDomain, DoubleSphereBoundaryFollowsW2) {
  // The projection domain ends exactly at z = −w₂·‖p‖.
  const ModelCase c = find_case("euroc_ds_cam0");
  const auto cam = make_model(c);
  const double xi = c.params[4], alpha = c.params[5];
  const double w1 = alpha > 0.5 ? (1 - alpha) / alpha : alpha / (1 - alpha);
  const double w2 = (w1 + xi) / std::sqrt(2 * w1 * xi + xi * xi + 1);
  const double boundary = std::acos(-w2);  // angle from +z where z/‖p‖ = −w₂
  Eigen::Vector2d px;
  EXPECT_TRUE(cam.project({std::sin(boundary - 1e-6), 0, std::cos(boundary - 1e-6)}, px));
  EXPECT_FALSE(cam.project({std::sin(boundary + 1e-6), 0, std::cos(boundary + 1e-6)}, px));
}

TEST(CameraModelDomain, Kb4AcceptsPointsBehindTheCameraButNotOnTheBackAxis) {
  const auto cam = make_model(find_case("msdmi_kb4_cam0"));
  Eigen::Vector2d px;
  EXPECT_TRUE(cam.project({0.5, 0.1, -1.0}, px));   // as Basalt: no field-of-view limit
  EXPECT_FALSE(cam.project({0.0, 0.0, -1.0}, px));  // on the axis: pinhole rule z ≥ ε_s
  EXPECT_TRUE(cam.project({0.0, 0.0, 1.0}, px));
}

TEST(CameraModelDomain, Kb4RejectsPixelsWhereThePolynomialFoldsBack) {
  const ModelCase c = find_case("odyssey_kb4_cam0");
  const auto cam = make_model(c);
  Eigen::Vector3d b;
  EXPECT_TRUE(cam.unproject({c.params[2] + 300, c.params[3]}, b));   // θ ≈ 58°
  EXPECT_FALSE(cam.unproject({c.params[2] + 380, c.params[3]}, b));  // beyond max d(θ)
}

TEST(CameraModelDomain, Kb4FisheyeCornersRoundTrip) {
  // msdmi's corners are 79° off the axis, where Basalt's 3 Newton iterations alone leave 7 px.
  const ModelCase c = find_case("msdmi_kb4_cam0");
  const auto cam = make_model(c);
  Eigen::Vector3d b;
  ASSERT_TRUE(cam.unproject({0, 0}, b));
  EXPECT_GT(std::acos(b.z()), 78.0 * 3.14159265 / 180);
  Eigen::Vector2d px;
  ASSERT_TRUE(cam.project(b, px));
  EXPECT_LT(px.norm(), 1e-9);
}

TEST(CameraModelDomain, Radtan8RejectsPointsBeyondRpmax) {
  const ModelCase c = find_case("odyssey_rt8_cam0");
  const auto cam = make_model(c);
  EXPECT_DOUBLE_EQ(cam.rpmax(), c.rpmax);
  Eigen::Vector2d px;
  EXPECT_TRUE(cam.project({0.999 * c.rpmax, 0, 1}, px));
  EXPECT_FALSE(cam.project({1.001 * c.rpmax, 0, 1}, px));
  EXPECT_FALSE(cam.project({0.1, 0, -1}, px));
  EXPECT_FALSE(cam.project({0.0, 0, 5e-6}, px));
}

TEST(CameraModelDomain, Radtan8UnprojectRejectsSolutionsBeyondRpmax) {
  // A pixel whose undistorted radius exceeds rpmax: take the image of a radius just inside rpmax
  // and a tighter rpmax for the same lens.
  ModelCase c = find_case("odyssey_rt8_cam0");
  const auto cam = make_model(c);
  Eigen::Vector2d px;
  cam.project({0.9 * c.rpmax, 0, 1}, px);
  Eigen::Vector3d b;
  EXPECT_TRUE(cam.unproject(px, b));
  c.rpmax *= 0.5;
  EXPECT_FALSE(make_model(c).unproject(px, b));
}

TEST(CameraModelDomain, Radtan8EstimatedRpmaxIsWhereTheRadialMapFolds) {
  // Reverb cam3's rational distortion folds back near r = 2.7; with rpmax = −1 the model finds it:
  // the distorted radius grows up to rpmax/0.85 and shrinks right after.
  ModelCase c = find_case("reverb_rt8_cam3");
  c.rpmax = -1;
  const auto cam = make_model(c);
  ASSERT_GT(cam.rpmax(), 0.0);
  const double fold = cam.rpmax() / 0.85;
  const CameraModel<double> unbounded(c.type, cam.params(), 0.0);
  EXPECT_DOUBLE_EQ(unbounded.rpmax(), 0.0);
  const auto radius_px = [&](double r) {
    Eigen::Vector2d px;
    unbounded.project({r, 0, 1}, px);
    return px.x() - c.params[2];
  };
  EXPECT_LT(radius_px(0.99 * fold), radius_px(0.995 * fold));
  EXPECT_GT(radius_px(1.005 * fold), radius_px(1.01 * fold));
  // EuRoC's radtan4 (k1 < 0, k2 > 0, 9k1² < 20k2) never folds: no limit.
  EXPECT_EQ(make_model(find_case("euroc_rt8_cam0")).rpmax(), 0.0);
}

// --- cross-model agreement on real data -------------------------------------------------------

/// Max and mean pixel distance when pixels of `from` are unprojected and projected with `to`.
std::pair<double, double> transfer_error_px(const ModelCase& from, const ModelCase& to) {
  const auto a = make_model(from);
  const auto b = make_model(to);
  double max_px = 0, sum_px = 0;
  int n = 0;
  for (const auto& px : image_grid(from.width, from.height, 8.0)) {
    Eigen::Vector3d bearing;
    Eigen::Vector2d px2;
    if (!a.unproject(px, bearing) || !b.project(bearing, px2)) continue;
    const double e = (px2 - px).norm();
    max_px = std::max(max_px, e);
    sum_px += e;
    ++n;
  }
  return {max_px, sum_px / n};
}

TEST(CameraModelCrossCheck, DoubleSphereAndEucmCalibrationsOfOneLensAgree) {
  // Basalt calibrated the same EuRoC and TUM-VI lenses with DS and with EUCM; a formula error in
  // either model would show up as pixels of disagreement. Measured: EuRoC max 0.057 px mean 0.006 px;
  // TUM-VI mean 0.026 px, max 1.11 px in the corners, which lie outside its fisheye image circle
  // (no calibration data there, so the two models extrapolate differently).
  const auto [euroc_max, euroc_mean] = transfer_error_px(find_case("euroc_ds_cam0"), find_case("euroc_eucm_cam0"));
  EXPECT_LT(euroc_max, 0.1);
  EXPECT_LT(euroc_mean, 0.01);
  const auto [tumvi_max, tumvi_mean] = transfer_error_px(find_case("tumvi_ds_cam0"), find_case("tumvi_eucm_cam0"));
  EXPECT_LT(tumvi_max, 2.0) << "mean " << tumvi_mean;
  EXPECT_LT(tumvi_mean, 0.05);
}

// --- names and construction -----------------------------------------------------------------

TEST(CameraModelNames, RoundTripAndCounts) {
  for (const CameraType t : {CameraType::Pinhole, CameraType::PinholeRadtan8, CameraType::KannalaBrandt4,
                             CameraType::DoubleSphere, CameraType::Eucm, CameraType::Ucm}) {
    EXPECT_EQ(camera_type_from_name(camera_type_name(t)), t);
    EXPECT_EQ(num_params(t), static_cast<int>(param_names(t).size()));
    EXPECT_EQ(param_names(t)[0], "fx");
    EXPECT_EQ(param_names(t)[3], "cy");
  }
  EXPECT_EQ(num_params(CameraType::PinholeRadtan8), 12);
  EXPECT_EQ(param_names(CameraType::DoubleSphere)[4], "xi");
  EXPECT_EQ(param_names(CameraType::PinholeRadtan8)[6], "p1");
}

TEST(CameraModelNames, UnknownNameListsTheAcceptedOnes) {
  try {
    (void)camera_type_from_name("fisheye62");
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_STREQ(
        e.what(),
        "camera_type \"fisheye62\" is not supported (expected one of: pinhole, pinhole-radtan8, kb4, ds, eucm, ucm)");
  }
}

TEST(CameraModelConstruction, WrongParameterCountThrows) {
  EXPECT_THROW(CameraModel<double>(CameraType::DoubleSphere, Eigen::VectorXd::Ones(4)), Error);
  try {
    CameraModel<double>(CameraType::KannalaBrandt4, Eigen::VectorXd::Ones(6));
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "camera model \"kb4\" needs 8 intrinsic parameters, got 6");
  }
}

TEST(CameraModelConstruction, NonFiniteParameterThrows) {
  Eigen::VectorXd p(4);
  p << 500, 500, std::nan(""), 240;
  EXPECT_THROW(CameraModel<double>(CameraType::Pinhole, p), Error);
}

TEST(CameraModelConstruction, CastKeepsTypeParamsAndRpmax) {
  const auto cam = make_model(find_case("odyssey_rt8_cam0"));
  const auto camf = cam.cast<float>();
  EXPECT_EQ(camf.type(), CameraType::PinholeRadtan8);
  EXPECT_EQ(camf.params().size(), 12);
  EXPECT_FLOAT_EQ(camf.params()[4], static_cast<float>(cam.params()[4]));
  EXPECT_FLOAT_EQ(camf.rpmax(), static_cast<float>(cam.rpmax()));
}

TEST(CameraModelConstruction, DefaultIsAPinhole) {
  const CameraModel<double> cam;
  EXPECT_EQ(cam.type(), CameraType::Pinhole);
  EXPECT_EQ(cam.params().size(), 4);
}

}  // namespace
}  // namespace vkvio::camera
