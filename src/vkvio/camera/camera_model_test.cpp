// SPDX-License-Identifier: BSD-3-Clause
// One property suite run on every camera model with real intrinsics (values copied from
// ../shared/data/calib/*.json so this test does not need ../shared): round trips over the whole
// image, analytic Jacobians against central differences, the valid domain, and float against double.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "vkvio/camera/camera_model.hpp"
#include "vkvio/core/error.hpp"

namespace vkvio::camera {
namespace {

struct ModelCase {
  std::string name;
  CameraType type;
  std::vector<double> params;
  double rpmax;
  int width;
  int height;
  /// Fraction of the image grid that must unproject validly (the rest lies beyond rpmax).
  double min_valid_fraction = 1.0;
};

std::ostream& operator<<(std::ostream& os, const ModelCase& c) { return os << c.name; }

CameraModel<double> make_model(const ModelCase& c) {
  return CameraModel<double>(
      c.type, Eigen::Map<const Eigen::VectorXd>(c.params.data(), static_cast<Eigen::Index>(c.params.size())), c.rpmax);
}

std::vector<ModelCase> model_cases() {
  return {
      // kitti_raw_0001/basalt_calib.json cam0
      {"kitti_pinhole", CameraType::Pinhole, {721.5377, 721.5377, 609.5593, 172.854}, 0, 1242, 375},
      // basalt_euroc_ds_calib.json cam0, cam1
      {"euroc_ds_cam0",
       CameraType::DoubleSphere,
       {349.7560023050409, 348.72454229977035, 365.89440762590147, 249.32995565708703, -0.2409573942178872,
        0.566996899163044},
       0,
       752,
       480},
      {"euroc_ds_cam1",
       CameraType::DoubleSphere,
       {361.6713883800533, 360.5856493689301, 379.40818394080867, 255.9772968522045, -0.21300835384809327,
        0.5767008625037023},
       0,
       752,
       480},
      // basalt_tumvi_512_ds_calib.json cam0
      {"tumvi_ds_cam0",
       CameraType::DoubleSphere,
       {158.28600034966976, 158.2743455478755, 254.96116578191652, 256.8894394501779, -0.17213086034353242,
        0.5931177593944744},
       0,
       512,
       512},
      // basalt_euroc_eucm_calib.json cam0
      {"euroc_eucm_cam0",
       CameraType::Eucm,
       {460.76484651566466, 459.4051018049483, 365.8937161309615, 249.33499869752444, 0.5903365915227143,
        1.127468196965374},
       0,
       752,
       480},
      // basalt_tumvi_512_eucm_calib.json cam0
      {"tumvi_eucm_cam0",
       CameraType::Eucm,
       {191.14799836282188, 191.13150963902817, 254.9585771534443, 256.88154645599445, 0.6291060881178562,
        1.0418067381860867},
       0,
       512,
       512},
      // No UCM calibration ships with Basalt: the EuRoC EUCM cam0 with β = 1 is a UCM.
      {"euroc_ucm_cam0",
       CameraType::Ucm,
       {460.76484651566466, 459.4051018049483, 365.8937161309615, 249.33499869752444, 0.5903365915227143},
       0,
       752,
       480},
      // monadofork_msdmi_calib.json cam0 (Valve Index, 960×960 fisheye)
      {"msdmi_kb4_cam0",
       CameraType::KannalaBrandt4,
       {420.52740656467927, 420.668449021409, 469.48259744072743, 479.1369038467134, 0.19293820423427943,
        0.04211519667505778, -0.2331148927645627, 0.09541027202996667},
       0,
       960,
       960},
      // monadofork_odysseyplus_kb4_calib.json cam0
      {"odyssey_kb4_cam0",
       CameraType::KannalaBrandt4,
       {268.195975920864, 268.0574654154223, 323.31709283956957, 245.75222869648525, 0.0786766526301811,
        -0.030847669265979545, 0.20850845540314142, -0.1196923005962833},
       // Its polynomial folds back at θ ≈ 62° (d'(θ) = 0, r ≈ 330 px): the image corners beyond
       // have no unique ray (measured: 93.3 % of the grid valid).
       0,
       640,
       480,
       0.93},
      // monadofork_euroc_rt8_calib.json cam0 (EuRoC's radtan4; rpmax = −1: estimated)
      {"euroc_rt8_cam0",
       CameraType::PinholeRadtan8,
       {460.76484651566466, 459.4051018049483, 365.8937161309615, 249.33499869752444, -0.28340811, 0.07395907,
        0.00019359, 1.76187114e-05, 0, 0, 0, 0},
       -1,
       752,
       480},
      // monadofork_odysseyplus_rt8_calib.json cam0 (rational, rpmax given)
      {"odyssey_rt8_cam0",
       CameraType::PinholeRadtan8,
       {269.0600776672363, 269.1679859161377, 324.3333053588867, 245.22674560546875, 0.6257319450378418,
        0.4661203622817993, -0.00018502399325370789, -4.288297350285575e-05, 0.004179582931101322, 0.8943193554878235,
        0.5425397753715515, 0.06621214747428894},
       2.794111490249634,
       640,
       480,
       0.985},  // corners beyond rpmax (measured 98.98 % valid)
      // monadofork_reverbg2v2_calib.json cam3 (the strongest distortion of the shipped files)
      {"reverb_rt8_cam3",
       CameraType::PinholeRadtan8,
       {269.9808987218249, 269.82076215245615, 319.68889878682285, 231.3927248623884, 1.2392768215509267,
        1.1654287666581455, -0.00039681538787651125, -0.00010710577898654932, -0.023350686669964853, 1.4963673920946077,
        1.4417339326061702, 0.09151484955579714},
       2.2405230121138824,
       640,
       480,
       0.97},  // measured 97.4 % valid
  };
}

/// Pixels on a grid over the whole image, borders included.
std::vector<Eigen::Vector2d> image_grid(int width, int height, double step_px) {
  std::vector<Eigen::Vector2d> out;
  for (double v = 0; v <= height - 1 + 1e-9; v += step_px) {
    for (double u = 0; u <= width - 1 + 1e-9; u += step_px) out.emplace_back(u, v);
  }
  for (double u = 0; u <= width - 1; u += step_px) out.emplace_back(u, height - 1);
  for (double v = 0; v <= height - 1; v += step_px) out.emplace_back(width - 1, v);
  return out;
}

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

// --- valid domain ---------------------------------------------------------------------------

ModelCase find_case(const std::string& name) {
  for (const auto& c : model_cases()) {
    if (c.name == name) return c;
  }
  throw Error("no model case " + name);
}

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
