// SPDX-License-Identifier: BSD-3-Clause
// The checks of a dataset's sensors against each other before the first frame: IMU span vs image
// span (each way they can fail to overlap), rates that betray wrong time units, ground truth.
#include "vkvio/io/dataset_checks.hpp"

#include <gtest/gtest.h>

#include "io_test_fixtures.hpp"
#include "test_data.hpp"
#include "test_rigs.hpp"
#include "vkvio/camera/calibration_checks.hpp"
#include "vkvio/io/calibration_io.hpp"

namespace vkvio::io {
namespace {

using namespace test_fixtures;

/// A dataset in memory: only timestamps matter to these checks.
class FakeDataset : public DatasetReader {
 public:
  FakeDataset(std::vector<int64_t> frames_ns, std::vector<int64_t> imu_ns) : frames_(std::move(frames_ns)) {
    for (const int64_t t : imu_ns) imu_.push_back({t, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 9.81)});
    info_.root = "fake";
    info_.num_cameras = 2;
    info_.resolution = {{752, 480}, {752, 480}};
    info_.num_frames = frames_.size();
    info_.frame_list_path = "fake/mav0/cam0/data.csv";
    info_.imu_path = "fake/mav0/imu0/data.csv";
  }
  const DatasetInfo& info() const override { return info_; }
  const std::vector<int64_t>& frame_timestamps_ns() const override { return frames_; }
  FrameSet load_frame(std::size_t) const override { return {}; }
  const std::vector<ImuSample>& imu() const override { return imu_; }
  const std::vector<GroundTruthPose>& ground_truth() const override { return gt_; }

  DatasetInfo info_;
  std::vector<int64_t> frames_;
  std::vector<ImuSample> imu_;
  std::vector<GroundTruthPose> gt_;
};

std::vector<int64_t> times(int64_t first_ns, int64_t step_ns, std::size_t n) {
  std::vector<int64_t> t(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = first_ns + static_cast<int64_t>(i) * step_ns;
  return t;
}

constexpr int64_t kT0 = 1'403'715'273'262'142'976;
constexpr int64_t kFrameNs = 50'000'000;  // 20 Hz
constexpr int64_t kImuNs = 5'000'000;     // 200 Hz

/// 40 frames over 1.95 s; the IMU from `imu_start` for `imu_samples` samples.
FakeDataset dataset(int64_t imu_start_ns, std::size_t imu_samples) {
  return FakeDataset(times(kT0, kFrameNs, 40), times(imu_start_ns, kImuNs, imu_samples));
}

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

TEST(ImuCoverage, FullCoverageIsSilentAndCoversEveryFrame) {
  InputFindings out;
  const ImuCoveredFrames covered = check_imu_coverage(dataset(kT0 - kImuNs, 500), out);
  EXPECT_TRUE(out.empty()) << joined(out.warnings()) << joined(out.errors());
  EXPECT_EQ(covered.first, 0u);
  EXPECT_EQ(covered.end, 40u);
}

TEST(ImuCoverage, NoImuIsAnError) {
  InputFindings out;
  (void)check_imu_coverage(FakeDataset(times(kT0, kFrameNs, 40), {}), out);
  ASSERT_EQ(out.errors().size(), 1u);
  EXPECT_CONTAINS(out.errors()[0], "has no IMU");
}

TEST(ImuCoverage, ImuWhollyAfterTheImagesIsAnErrorWithBothSpans) {
  InputFindings out;
  const ImuCoveredFrames covered = check_imu_coverage(dataset(kT0 + 10'000'000'000, 500), out);
  ASSERT_EQ(out.errors().size(), 1u) << joined(out.warnings());
  EXPECT_CONTAINS(out.errors()[0], "fake/mav0/imu0/data.csv: the IMU lies wholly after the images (8.050 s after them");
  EXPECT_CONTAINS(out.errors()[0], "frames t_ns [1403715273262142976, 1403715275212142976] (1.950 s)");
  EXPECT_EQ(covered.size(), 0u);
}

TEST(ImuCoverage, ImuWhollyBeforeTheImagesIsAnError) {
  InputFindings out;
  (void)check_imu_coverage(dataset(kT0 - 200'000'000'000, 500), out);
  ASSERT_EQ(out.errors().size(), 1u);
  EXPECT_CONTAINS(out.errors()[0], "the IMU lies wholly before the images");
}

TEST(ImuCoverage, ImuStartingLateSkipsTheFramesBeforeItWithAWarning) {
  InputFindings out;
  // The IMU starts 1 s (20 frames) after the first frame.
  const ImuCoveredFrames covered = check_imu_coverage(dataset(kT0 + 1'000'000'000, 500), out);
  EXPECT_TRUE(out.errors().empty()) << joined(out.errors());
  ASSERT_EQ(out.warnings().size(), 1u);
  EXPECT_CONTAINS(out.warnings()[0], "the IMU starts 1.000 s after the first frame: the first 20 frames");
  EXPECT_CONTAINS(out.warnings()[0], "the run starts at frame 20");
  EXPECT_EQ(covered.first, 20u);
  EXPECT_EQ(covered.end, 40u);
}

TEST(ImuCoverage, ImuEndingEarlyLeavesTheLastFramesOutWithAWarning) {
  InputFindings out;
  // 201 samples: the IMU ends exactly 1 s after the first frame, on frame 20.
  const ImuCoveredFrames covered = check_imu_coverage(dataset(kT0, 201), out);
  EXPECT_TRUE(out.errors().empty()) << joined(out.errors());
  ASSERT_EQ(out.warnings().size(), 1u);
  EXPECT_CONTAINS(out.warnings()[0], "the IMU ends 0.950 s before the last frame: the last 19 frames");
  EXPECT_CONTAINS(out.warnings()[0], "the run ends at frame 20");
  EXPECT_EQ(covered.first, 0u);
  EXPECT_EQ(covered.end, 21u);
}

TEST(ImuCoverage, OneFrameInsideTheImuIsAnError) {
  InputFindings out;
  (void)check_imu_coverage(dataset(kT0 + 39 * kFrameNs, 100), out);  // starts on the last frame
  ASSERT_EQ(out.errors().size(), 1u);
  EXPECT_CONTAINS(out.errors()[0], "only 1 frame lies inside the IMU's span");
}

TEST(ImuCoverage, LongGapsWithinTheFramesAreAWarning) {
  std::vector<int64_t> imu = times(kT0 - kImuNs, kImuNs, 500);
  imu.erase(imu.begin() + 100, imu.begin() + 250);  // 0.755 s without samples
  InputFindings out;
  (void)check_imu_coverage(FakeDataset(times(kT0, kFrameNs, 40), imu), out);
  ASSERT_EQ(out.warnings().size(), 1u);
  EXPECT_CONTAINS(out.warnings()[0], "1 gap longer than 0.5 s within the frames (largest 0.755 s");
}

TEST(SensorRates, MicrosecondFrameTimestampsAreAnError) {
  FakeDataset d(times(1'403'715'273'262'142, 50'000, 40), times(1'403'715'273'262'142, 5'000 * 1000, 100));
  InputFindings out;
  check_sensor_rates(d, test::pinhole_stereo_752x480(), "calib.json", out);
  ASSERT_FALSE(out.errors().empty());
  EXPECT_CONTAINS(out.errors()[0], "fake/mav0/cam0/data.csv: frames are 50000 ns apart (median), 20000 Hz");
}

TEST(SensorRates, MicrosecondImuTimestampsAreAnError) {
  FakeDataset d(times(kT0, kFrameNs, 40), times(kT0, 5'000, 100));
  InputFindings out;
  check_sensor_rates(d, test::pinhole_stereo_752x480(), "calib.json", out);
  ASSERT_EQ(out.errors().size(), 1u);
  EXPECT_CONTAINS(out.errors()[0], "fake/mav0/imu0/data.csv: samples are 5000 ns apart (median), 200000 Hz");
}

TEST(SensorRates, ASlowImuIsAForcibleError) {
  FakeDataset d(times(kT0, kFrameNs, 40), times(kT0, 100'000'000, 30));  // 10 Hz
  InputFindings out;
  check_sensor_rates(d, test::pinhole_stereo_752x480(), "calib.json", out);
  ASSERT_EQ(out.errors().size(), 1u);
  EXPECT_CONTAINS(out.errors()[0], "too slow to carry the pose");
  EXPECT_TRUE(out.errors(/*force=*/true).empty());
}

TEST(SensorRates, CalibrationRateFarFromTheMeasuredOneIsAWarning) {
  camera::Calibration calib = test::pinhole_stereo_752x480();
  calib.imu.imu_update_rate_hz = 800;
  InputFindings out;
  check_sensor_rates(dataset(kT0, 500), calib, "calib.json", out);
  ASSERT_EQ(out.warnings().size(), 1u);
  EXPECT_CONTAINS(out.warnings()[0],
                  "calib.json: value0.imu_update_rate = 800 Hz but fake/mav0/imu0/data.csv is sampled at 200.0 Hz");
}

TEST(SensorRates, GroundTruthOutsideTheFramesIsAWarning) {
  FakeDataset d = dataset(kT0, 500);
  d.gt_.push_back({kT0 + 100'000'000'000, SE3d()});
  d.info_.ground_truth_path = "fake/mav0/state_groundtruth_estimate0/data.csv";
  InputFindings out;
  check_sensor_rates(d, test::pinhole_stereo_752x480(), "calib.json", out);
  ASSERT_EQ(out.warnings().size(), 1u);
  EXPECT_CONTAINS(out.warnings()[0], "does not overlap the frames");
}

TEST(SensorRates, TheFrontendAloneSkipsTheImuChecks) {
  FakeDataset d(times(kT0, kFrameNs, 40), times(kT0, 5'000, 100));  // an IMU in µs
  InputFindings out;
  check_sensor_rates(d, test::pinhole_stereo_752x480(), "calib.json", out, /*check_imu=*/false);
  EXPECT_TRUE(out.empty());
}

TEST(ImuUnits, AnAccelerometerInGIsAForcibleError) {
  FakeDataset d = dataset(kT0, 500);
  for (ImuSample& s : d.imu_) s.accel_m_s2 = Eigen::Vector3d(0.02, -0.01, 1.0);  // g
  InputFindings out;
  check_imu_units(d, out);
  ASSERT_EQ(out.errors().size(), 1u);
  EXPECT_CONTAINS(out.errors()[0],
                  "fake/mav0/imu0/data.csv: the accelerometer reads 1.000 m/s² (median magnitude within "
                  "the frames), gravity is 9.81: in g?");
  EXPECT_TRUE(out.errors(/*force=*/true).empty());
}

TEST(ImuUnits, AGyroInDegreesPerSecondIsAForcibleError) {
  FakeDataset d = dataset(kT0, 500);
  for (ImuSample& s : d.imu_) s.gyro_rad_s = Eigen::Vector3d(30.0, -20.0, 5.0);  // deg/s
  InputFindings out;
  check_imu_units(d, out);
  ASSERT_EQ(out.errors().size(), 1u);
  EXPECT_CONTAINS(out.errors()[0], "the gyro reads 36.4 rad/s (median magnitude within the frames): in deg/s?");
}

TEST(ImuUnits, GravityInMetresPerSecondSquaredPasses) {
  InputFindings out;
  check_imu_units(dataset(kT0, 500), out);  // 9.81 m/s², 0 rad/s
  EXPECT_TRUE(out.empty());
}

TEST(DatasetAgainstCalibration, CameraCountAndResolutionAreErrors) {
  FakeDataset d = dataset(kT0, 500);
  camera::Calibration calib = test::pinhole_stereo_752x480();
  calib.resolution[1] = {640, 480};
  InputFindings out;
  check_against_calibration(d, calib, "calib.json", out);
  ASSERT_EQ(out.errors().size(), 1u);
  EXPECT_CONTAINS(out.errors()[0], "image of camera 1 is 752x480 but calibration calib.json has resolution 640x480");
  calib.cameras.pop_back();
  InputFindings count;
  check_against_calibration(d, calib, "calib.json", count);
  ASSERT_EQ(count.errors().size(), 1u);
  EXPECT_CONTAINS(count.errors()[0], "dataset fake has 2 cameras, calibration calib.json has 1");
}

TEST(CalibrationChecksOnRealFiles, EveryShippedCalibrationPasses) {
  // The physical checks must not reject a real rig: every calibration of data/calib (EuRoC,
  // TUM-VI, Hilti, MSD, Odyssey+, Reverb G2, Index; all those of ../shared/data/calib too).
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(vkvio::test::repo_data_dir() / "calib")) {
    if (entry.path().filename().string().find("_calib.json") != std::string::npos) files.push_back(entry.path());
  }
  ASSERT_GE(files.size(), 12u);
  for (const fs::path& file : files) {
    InputFindings out;
    camera::check_calibration(load_calibration(file), file.string(), out);
    EXPECT_TRUE(out.errors().empty()) << out.errors().front();
  }
}

TEST(ImuCoverage, RealDatasetFilesWithAnImuThatEndsEarly) {
  // The same check through the ASL reader, on files.
  const fs::path dir = vkvio::test::make_temp_dir("imu_coverage");
  AslSpec spec;
  spec.num_frames = 10;
  write_asl_dataset(dir, spec);
  std::string imu = "#t,wx,wy,wz,ax,ay,az\n";
  for (int64_t t = kFirstFrameNs; t <= frame_t_ns(4); t += kImuPeriodNs) imu += fmt::format("{},0,0,0,0,0,9.81\n", t);
  write_text(dir / "mav0" / "imu0" / "data.csv", imu);
  const auto reader = open_dataset(dir);
  InputFindings out;
  const ImuCoveredFrames covered = check_imu_coverage(*reader, out);
  EXPECT_EQ(covered.end, 5u);
  ASSERT_EQ(out.warnings().size(), 1u);
  EXPECT_CONTAINS(out.warnings()[0], (dir / "mav0" / "imu0" / "data.csv").string() +
                                         ": the IMU ends 0.250 s before the last frame: the last 5 frames");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace vkvio::io
