// SPDX-License-Identifier: BSD-3-Clause
// The one call `vkvio run`, `bench` and `track` make before the first frame: every input check,
// --force, the error text and the frames left to run.
#include "vkvio/pipeline/run_input_checks.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "test_data.hpp"
#include "test_rigs.hpp"
#include "test_text.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/io/calibration_io.hpp"

namespace vkvio::pipeline {
namespace {

namespace fs = std::filesystem;

class FakeDataset : public io::DatasetReader {
 public:
  FakeDataset(std::size_t num_frames, int64_t imu_first_ns, std::size_t imu_samples) {
    for (std::size_t i = 0; i < num_frames; ++i) frames_.push_back(kT0 + static_cast<int64_t>(i) * 50'000'000);
    for (std::size_t k = 0; k < imu_samples; ++k) {
      imu_.push_back(
          {imu_first_ns + static_cast<int64_t>(k) * 5'000'000, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 9.81)});
    }
    info_.root = "seq";
    info_.num_cameras = 2;
    info_.resolution = {{752, 480}, {752, 480}};
    info_.num_frames = num_frames;
    info_.frame_list_path = "seq/mav0/cam0/data.csv";
    info_.imu_path = "seq/mav0/imu0/data.csv";
  }
  const io::DatasetInfo& info() const override { return info_; }
  const std::vector<int64_t>& frame_timestamps_ns() const override { return frames_; }
  FrameSet load_frame(std::size_t) const override { return {}; }
  const std::vector<ImuSample>& imu() const override { return imu_; }
  const std::vector<io::GroundTruthPose>& ground_truth() const override { return gt_; }

  static constexpr int64_t kT0 = 1'403'715'273'262'142'976;
  io::DatasetInfo info_;
  std::vector<int64_t> frames_;
  std::vector<ImuSample> imu_;
  std::vector<io::GroundTruthPose> gt_;
};

using test::error_of;

RunInputOptions quiet(std::vector<std::string>* warnings, bool force = false) {
  RunInputOptions options = run_input_options("calib.json", "cfg.json", force);
  options.on_warning = [warnings](const std::string& w) { warnings->push_back(w); };
  return options;
}

TEST(RunInputChecks, CleanInputsPassSilentlyAndRunEveryFrame) {
  const FakeDataset d(40, FakeDataset::kT0, 500);
  const backend::BackendConfig be;
  std::vector<std::string> warnings;
  const RunInputs inputs =
      require_run_inputs(d, test::pinhole_stereo_752x480(), frontend::FrontendConfig{}, &be, quiet(&warnings));
  EXPECT_TRUE(warnings.empty());
  io::FrameStreamOptions stream;
  inputs.restrict(stream);
  EXPECT_EQ(stream.first_frame, 0u);
  EXPECT_EQ(stream.max_frames, 40u);
}

TEST(RunInputChecks, EveryErrorIsOneLineAndTheFirstComesFirst) {
  const FakeDataset d(40, FakeDataset::kT0 + 100'000'000'000, 500);  // IMU wholly after the images
  camera::Calibration calib = test::pinhole_stereo_752x480();
  calib.imu.imu_update_rate_hz = -1;
  const backend::BackendConfig be;
  std::vector<std::string> warnings;
  const std::string text =
      error_of([&] { (void)require_run_inputs(d, calib, frontend::FrontendConfig{}, &be, quiet(&warnings)); });
  EXPECT_EQ(text.rfind("calib.json: value0.imu_update_rate = -1 Hz must be > 0", 0), 0u) << text;
  EXPECT_NE(text.find("\nerror: seq/mav0/imu0/data.csv: the IMU lies wholly after the images"), std::string::npos)
      << text;
}

TEST(RunInputChecks, ForceTurnsOnlyForcibleErrorsIntoWarnings) {
  const FakeDataset d(40, FakeDataset::kT0, 500);
  camera::Calibration calib = test::pinhole_stereo_752x480();
  calib.T_imu_cam[1] = calib.T_imu_cam[0];  // one optical centre: forcible
  const backend::BackendConfig be;
  std::vector<std::string> warnings;
  const std::string text =
      error_of([&] { (void)require_run_inputs(d, calib, frontend::FrontendConfig{}, &be, quiet(&warnings)); });
  EXPECT_NE(text.find("at one optical centre"), std::string::npos) << text;
  EXPECT_NE(text.find("[--force accepts it]"), std::string::npos) << text;
  (void)require_run_inputs(d, calib, frontend::FrontendConfig{}, &be, quiet(&warnings, /*force=*/true));
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("at one optical centre"), std::string::npos);
  EXPECT_NE(warnings[0].find("(accepted: --force)"), std::string::npos);
  // A focal length ≤ 0 is never accepted.
  Eigen::Vector4d p(-458, 457, 367, 248);
  calib.cameras[0] = camera::CameraModel<double>(camera::CameraType::Pinhole, p);
  EXPECT_NE(error_of([&] {
              (void)require_run_inputs(d, calib, frontend::FrontendConfig{}, &be, quiet(&warnings, true));
            }).find("focal lengths must be > 0"),
            std::string::npos);
}

TEST(RunInputChecks, PartialImuNarrowsTheFramesToRun) {
  // IMU from frame 10 to frame 30 of 40.
  const FakeDataset d(40, FakeDataset::kT0 + 10 * 50'000'000, 201);
  const backend::BackendConfig be;
  std::vector<std::string> warnings;
  const RunInputs inputs =
      require_run_inputs(d, test::pinhole_stereo_752x480(), frontend::FrontendConfig{}, &be, quiet(&warnings));
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_NE(warnings[0].find("the first 10 frames"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[1].find("the last 9 frames"), std::string::npos) << warnings[1];
  io::FrameStreamOptions stream;
  inputs.restrict(stream);
  EXPECT_EQ(stream.first_frame, 10u);
  EXPECT_EQ(stream.max_frames, 21u);
  io::FrameStreamOptions limited;
  limited.max_frames = 5;  // --max-frames 5
  inputs.restrict(limited);
  EXPECT_EQ(limited.first_frame, 10u);
  EXPECT_EQ(limited.max_frames, 5u);
}

TEST(RunInputChecks, TheFrontendAloneNeedsNoImu) {
  const FakeDataset d(40, 0, 0);
  std::vector<std::string> warnings;
  RunInputOptions options = quiet(&warnings);
  options.needs_imu = false;
  const RunInputs inputs =
      require_run_inputs(d, test::pinhole_stereo_752x480(), frontend::FrontendConfig{}, nullptr, options);
  EXPECT_EQ(inputs.covered.size(), 40u);
  options.needs_imu = true;
  EXPECT_NE(error_of([&] {
              (void)require_run_inputs(d, test::pinhole_stereo_752x480(), frontend::FrontendConfig{}, nullptr, options);
            }).find("has no IMU"),
            std::string::npos);
}

TEST(RunInputChecks, BackendSettingsThatDefeatTheRigWarnOrFail) {
  const FakeDataset d(40, FakeDataset::kT0, 500);
  backend::BackendConfig be;
  be.min_triangulation_dist_m = 0.2;  // above the 0.11 m baseline
  be.imu_gap_ns = 5'000'000;          // = the IMU's period
  std::vector<std::string> warnings;
  (void)require_run_inputs(d, test::pinhole_stereo_752x480(), frontend::FrontendConfig{}, &be, quiet(&warnings));
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_NE(
      warnings[0].find("cfg.json: value0.config.vio_min_triangulation_dist = 0.2 m exceeds the 0.1100 m baseline"),
      std::string::npos)
      << warnings[0];
  EXPECT_NE(warnings[1].find("vio_imu_gap_ms = 5.000 ms is not above the IMU's sample interval 5.000 ms"),
            std::string::npos)
      << warnings[1];
  be = backend::BackendConfig{};
  be.max_iterations = 0;
  EXPECT_NE(error_of([&] {
              (void)require_run_inputs(d, test::pinhole_stereo_752x480(), frontend::FrontendConfig{}, &be,
                                       quiet(&warnings));
            }).find("vio_max_iterations = 0"),
            std::string::npos);
}

TEST(RunInputChecks, RealEurocFilesAndCalibrationPass) {
  const auto dataset = io::open_dataset(test::real_euroc_dir());
  const fs::path calib_path = fs::path(VKVIO_SOURCE_DIR) / "data" / "calib" / "basalt_euroc_ds_calib.json";
  const camera::Calibration calib = io::load_calibration(calib_path);
  const backend::BackendConfig be;
  std::vector<std::string> warnings;
  const RunInputs inputs = require_run_inputs(*dataset, calib, frontend::FrontendConfig{}, &be, quiet(&warnings));
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  EXPECT_EQ(inputs.covered.size(), dataset->info().num_frames);
}

}  // namespace
}  // namespace vkvio::pipeline
