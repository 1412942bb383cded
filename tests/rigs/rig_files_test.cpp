// SPDX-License-Identifier: BSD-3-Clause
// The per-rig files of data/config/ and data/calib/ (docs/rigs.md): every config loads with both
// config readers without a warning and holds the values chosen for its rig, every calibration
// loads with the expected cameras, and each rig's image_safe_radius keeps detection inside the
// part of the image where its lens model is valid.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "vkvio/backend/backend_config_json.hpp"
#include "vkvio/camera/calibration.hpp"
#include "vkvio/frontend/frontend_config.hpp"
#include "vkvio/io/calibration_io.hpp"

namespace vkvio {
namespace {

namespace fs = std::filesystem;

fs::path repo_data() { return fs::path(VKVIO_SOURCE_DIR) / "data"; }

struct RigFiles {
  std::string rig;    ///< data/config/<rig>.json
  std::string calib;  ///< data/calib/<calib>
  std::size_t num_cameras;
  camera::CameraType model;
  int width, height;
  int grid_size_px;
  float safe_radius_px;
  bool use_lm;  ///< only TUM-VI's config differs
};

void PrintTo(const RigFiles& r, std::ostream* os) { *os << r.rig; }

const std::vector<RigFiles>& rigs() {
  using camera::CameraType;
  static const std::vector<RigFiles> kRigs = {
      {"euroc", "basalt_euroc_ds_calib.json", 2, CameraType::DoubleSphere, 752, 480, 50, 0, true},
      {"tumvi_512", "basalt_tumvi_512_ds_calib.json", 2, CameraType::DoubleSphere, 512, 512, 40, 320, false},
      {"odysseyplus", "monadofork_odysseyplus_kb4_calib.json", 2, CameraType::KannalaBrandt4, 640, 480, 40, 345, true},
      {"reverbg2", "monadofork_reverbg2v2_calib.json", 4, CameraType::PinholeRadtan8, 640, 480, 50, 330, true},
      {"index", "monadofork_msdmi_calib.json", 2, CameraType::KannalaBrandt4, 960, 960, 50, 472, true},
      {"hilti_opposite", "monadofork_hilti_ds_cams34_calib.json", 2, CameraType::DoubleSphere, 720, 540, 50, 0, true},
  };
  return kRigs;
}

class RigFilesTest : public ::testing::TestWithParam<RigFiles> {};

TEST_P(RigFilesTest, ConfigLoadsWithoutWarningsAndHoldsTheRigValues) {
  const RigFiles& r = GetParam();
  const fs::path path = repo_data() / "config" / (r.rig + ".json");
  std::vector<std::string> warnings;
  const frontend::FrontendConfig fe = frontend::load_frontend_config(path, &warnings);
  const backend::BackendConfig be = backend::load_backend_config(path, &warnings);
  EXPECT_TRUE(warnings.empty()) << warnings.front();

  EXPECT_EQ(fe.detection_grid_size_px, r.grid_size_px);
  EXPECT_FLOAT_EQ(fe.image_safe_radius_px, r.safe_radius_px);
  // The N-camera settings of the Monado fork (docs/rigs.md, Configs), the same on every rig.
  EXPECT_TRUE(fe.detection_nonoverlap);
  EXPECT_EQ(fe.matching_guess, frontend::MatchingGuess::ReprojectAverageDepth);
  EXPECT_DOUBLE_EQ(fe.matching_default_depth_m, 2.0);
  EXPECT_EQ(fe.detection_num_points_cell, 1);
  EXPECT_EQ(fe.detection_min_threshold, 5);
  EXPECT_EQ(fe.detection_max_threshold, 40);
  EXPECT_TRUE(fe.predict_with_imu);
  EXPECT_EQ(fe.pyramid_levels, 3);
  EXPECT_EQ(fe.patch_pattern, 51);
  EXPECT_EQ(fe.max_iterations, 5);
  EXPECT_FLOAT_EQ(fe.max_recovered_dist2_px2, 0.04f);
  EXPECT_FLOAT_EQ(fe.epipolar_error, 0.005f);
  EXPECT_EQ(fe.skip_frames, 1);

  EXPECT_EQ(be.max_states, 3);
  EXPECT_EQ(be.max_kfs, 7);
  EXPECT_EQ(be.min_frames_after_kf, 5);
  EXPECT_DOUBLE_EQ(be.new_kf_keypoints_thresh, 0.7);
  EXPECT_EQ(be.max_iterations, 7);
  EXPECT_DOUBLE_EQ(be.obs_std_dev_px, 0.5);
  EXPECT_DOUBLE_EQ(be.obs_huber_thresh_px, 1.0);
  EXPECT_TRUE(be.marg_lost_landmarks);
  EXPECT_TRUE(be.triangulate_with_all_cams);
  EXPECT_DOUBLE_EQ(be.lm_lambda_initial, r.use_lm ? 1e-4 : 1e-7);
}

TEST_P(RigFilesTest, CalibrationLoadsWithTheRigCameras) {
  const RigFiles& r = GetParam();
  const camera::Calibration calib = io::load_calibration(repo_data() / "calib" / r.calib);
  ASSERT_EQ(calib.num_cameras(), r.num_cameras);
  ASSERT_EQ(calib.resolution.size(), r.num_cameras);
  ASSERT_EQ(calib.T_imu_cam.size(), r.num_cameras);
  for (std::size_t cam = 0; cam < r.num_cameras; ++cam) {
    EXPECT_EQ(calib.cameras[cam].type(), r.model) << "camera " << cam;
    EXPECT_EQ(calib.resolution[cam], Eigen::Vector2i(r.width, r.height)) << "camera " << cam;
  }
}

/// The boundary of the lens model's domain in the image, one point per 0.5° of azimuth: along
/// each azimuth, rays from the optical axis outwards are projected until projection fails or the
/// image radius stops growing (a KB4 polynomial's fold at θ_max, a radtan8 lens's rpmax). Pixels
/// beyond it have no ray: semisynth renders them black, and FAST would find "corners" on the
/// black border. Uses projection only, so it does not depend on the unprojection's solver.
std::vector<Eigen::Vector2d> lens_domain_boundary(const camera::CameraModel<double>& model) {
  const Eigen::Vector2d principal = model.params().segment<2>(2);
  std::vector<Eigen::Vector2d> boundary;
  for (int step = 0; step < 720; ++step) {
    const double phi = step * M_PI / 360.0;
    Eigen::Vector2d last = principal;
    for (double theta = 1e-3; theta < M_PI; theta += 5e-4) {
      const Eigen::Vector3d ray(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
      Eigen::Vector2d px;
      if (!model.project(ray, px) || (px - principal).norm() <= (last - principal).norm()) break;
      last = px;
      if ((px - principal).norm() > 1e4) break;  // far outside any image
    }
    boundary.push_back(last);
  }
  return boundary;
}

TEST_P(RigFilesTest, SafeRadiusKeepsDetectionInsideTheLensDomain) {
  const RigFiles& r = GetParam();
  const camera::Calibration calib = io::load_calibration(repo_data() / "calib" / r.calib);
  const frontend::FrontendConfig fe = frontend::load_frontend_config(repo_data() / "config" / (r.rig + ".json"));
  const Eigen::Vector2d centre(r.width / 2.0, r.height / 2.0);
  const double border = fe.detection_border_px;
  for (std::size_t cam = 0; cam < calib.num_cameras(); ++cam) {
    const std::vector<Eigen::Vector2d> boundary = lens_domain_boundary(calib.cameras[cam]);
    if (fe.image_safe_radius_px > 0) {
      // The safe circle (about the image centre, as Basalt's test) stays >= 10 px inside the
      // boundary: a level-0 patch around a point on the circle sees no black pixels.
      double nearest = 1e9;
      for (const Eigen::Vector2d& b : boundary) nearest = std::min(nearest, (b - centre).norm());
      EXPECT_GE(nearest, fe.image_safe_radius_px + 10.0) << "camera " << cam;
    } else {
      // No circle: then the lens model must cover every pixel detection can use.
      for (const Eigen::Vector2d& b : boundary) {
        const bool inside_detectable =
            b.x() >= border && b.x() < r.width - border && b.y() >= border && b.y() < r.height - border;
        ASSERT_FALSE(inside_detectable) << "camera " << cam << ": lens domain ends at (" << b.transpose()
                                        << "), inside the detectable image";
      }
    }
  }
}

/// Every pixel where detection may put a point (inside the detection border and the safe
/// circle; 2-px grid) unprojects to a ray that projects back to it.
int pixels_failing_unprojection(const camera::CameraModel<double>& model, const RigFiles& r,
                                const frontend::FrontendConfig& fe, int* checked) {
  const Eigen::Vector2d centre(r.width / 2.0, r.height / 2.0);
  int failing = 0;
  for (int y = fe.detection_border_px; y < r.height - fe.detection_border_px; y += 2) {
    for (int x = fe.detection_border_px; x < r.width - fe.detection_border_px; x += 2) {
      const Eigen::Vector2d px(x, y);
      if (fe.image_safe_radius_px > 0 && (px - centre).norm() >= fe.image_safe_radius_px) continue;
      ++*checked;
      Eigen::Vector3d bearing;
      Eigen::Vector2d back;
      if (!model.unproject(px, bearing) || !model.project(bearing, back) || (back - px).norm() > 1e-3) ++failing;
    }
  }
  return failing;
}

void expect_unprojection_covers_detection(const RigFiles& r) {
  const camera::Calibration calib = io::load_calibration(repo_data() / "calib" / r.calib);
  const frontend::FrontendConfig fe = frontend::load_frontend_config(repo_data() / "config" / (r.rig + ".json"));
  for (std::size_t cam = 0; cam < calib.num_cameras(); ++cam) {
    int checked = 0;
    const int failing = pixels_failing_unprojection(calib.cameras[cam], r, fe, &checked);
    EXPECT_GT(checked, 10000) << "camera " << cam;
    EXPECT_EQ(failing, 0) << r.rig << " camera " << cam << ": " << failing << " of " << checked
                          << " detectable pixels do not unproject";
  }
}

// Odyssey+ covers its ring 335-379 px from the principal point, at the KB4 polynomial's fold
// (θ_max = 1.259 rad), since unproject_kb4 falls back to a bracketed solve there.
TEST_P(RigFilesTest, UnprojectionCoversTheDetectableImage) { expect_unprojection_covers_detection(GetParam()); }

INSTANTIATE_TEST_SUITE_P(Rigs, RigFilesTest, ::testing::ValuesIn(rigs()),
                         [](const ::testing::TestParamInfo<RigFiles>& param_info) { return param_info.param.rig; });

// The safe radii of the two headsets whose lens models end inside the image (Odyssey+ KB4,
// θ_max ≈ 72°; Reverb G2 radtan8 rpmax) were chosen ~20 px inside the lens domain's boundary
// nearest to the image centre. Check that they are not wastefully small: < 40 px inside.
TEST(RigFiles, HeadsetSafeRadiiAreTight) {
  for (const std::string rig : {"odysseyplus", "reverbg2"}) {
    const RigFiles* r = nullptr;
    for (const RigFiles& candidate : rigs()) {
      if (candidate.rig == rig) r = &candidate;
    }
    ASSERT_NE(r, nullptr);
    const camera::Calibration calib = io::load_calibration(repo_data() / "calib" / r->calib);
    const Eigen::Vector2d centre(r->width / 2.0, r->height / 2.0);
    double nearest = 1e9;
    for (std::size_t cam = 0; cam < calib.num_cameras(); ++cam) {
      for (const Eigen::Vector2d& b : lens_domain_boundary(calib.cameras[cam])) {
        nearest = std::min(nearest, (b - centre).norm());
      }
    }
    EXPECT_LT(nearest, r->safe_radius_px + 40.0)
        << rig << ": safe radius " << r->safe_radius_px << " px could be larger";
  }
}

double optical_axis_dot(const camera::Calibration& calib, std::size_t a, std::size_t b) {
  return calib.T_imu_cam[a].rotation_matrix().col(2).dot(calib.T_imu_cam[b].rotation_matrix().col(2));
}

// The opposite-facing pair is cameras 3 and 4 of the Hilti rig, unchanged and in that order, and
// the two look in opposite directions (no overlap at all).
TEST(RigFiles, HiltiOppositePairIsHiltiCameras3And4) {
  const camera::Calibration all = io::load_calibration(repo_data() / "calib" / "monadofork_hilti_ds_calib.json");
  const camera::Calibration pair =
      io::load_calibration(repo_data() / "calib" / "monadofork_hilti_ds_cams34_calib.json");
  ASSERT_EQ(all.num_cameras(), 5u);
  ASSERT_EQ(pair.num_cameras(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const std::size_t source = 3 + i;
    EXPECT_EQ(pair.cameras[i].params(), all.cameras[source].params());
    EXPECT_EQ(pair.resolution[i], all.resolution[source]);
    EXPECT_EQ(pair.T_imu_cam[i].matrix(), all.T_imu_cam[source].matrix());
  }
  EXPECT_EQ(pair.imu.calib_accel_bias, all.imu.calib_accel_bias);
  EXPECT_EQ(pair.imu.imu_update_rate_hz, all.imu.imu_update_rate_hz);
  EXPECT_LT(optical_axis_dot(pair, 0, 1), -0.99);
}

// The Reverb G2: cameras 0 and 1 look forward (axes within 20°), 2 and 3 sideways, opposite ways.
TEST(RigFiles, ReverbG2HasTwoFrontAndTwoSideCameras) {
  const camera::Calibration calib = io::load_calibration(repo_data() / "calib" / "monadofork_reverbg2v2_calib.json");
  ASSERT_EQ(calib.num_cameras(), 4u);
  EXPECT_GT(optical_axis_dot(calib, 0, 1), std::cos(20.0 * M_PI / 180.0));
  EXPECT_LT(std::abs(optical_axis_dot(calib, 0, 2)), 0.5);
  EXPECT_LT(std::abs(optical_axis_dot(calib, 0, 3)), 0.5);
  EXPECT_LT(optical_axis_dot(calib, 2, 3), -0.9);
}

}  // namespace
}  // namespace vkvio
