// SPDX-License-Identifier: BSD-3-Clause
// The calibration reader on Basalt JSON: every shipped file, save and load, each error naming the
// file and field, the format detection. EuRoC sensor.yaml and Kalibr YAML: calibration_yaml_test.cpp.
#include "vkvio/io/calibration_io.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "calibration_io_test_fixtures.hpp"
#include "io_test_fixtures.hpp"
#include "test_data.hpp"
#include "test_text.hpp"
#include "vkvio/core/error.hpp"

namespace vkvio::io {
namespace {

namespace fs = std::filesystem;
using camera::CameraType;
using test::error_of;
using test_fixtures::CalibrationIoTest;
using test_fixtures::expect_same_calibration;
using test_fixtures::write_text;

// --- the shipped Basalt JSON files ---------------------------------------------------------------

struct ShippedCalib {
  std::size_t num_cameras;
  CameraType type;
  int width, height;
};

const std::map<std::string, ShippedCalib>& shipped_calibs() {
  static const std::map<std::string, ShippedCalib> m = {
      {"basalt_euroc_ds_calib.json", {2, CameraType::DoubleSphere, 752, 480}},
      {"basalt_euroc_eucm_calib.json", {2, CameraType::Eucm, 752, 480}},
      {"basalt_tumvi_512_ds_calib.json", {2, CameraType::DoubleSphere, 512, 512}},
      {"basalt_tumvi_512_eucm_calib.json", {2, CameraType::Eucm, 512, 512}},
      {"monadofork_euroc_rt8_calib.json", {2, CameraType::PinholeRadtan8, 752, 480}},
      {"monadofork_hilti_ds_calib.json", {5, CameraType::DoubleSphere, 720, 540}},
      {"monadofork_hilti_ds_cams34_calib.json", {2, CameraType::DoubleSphere, 720, 540}},
      {"monadofork_index_calib.json", {2, CameraType::KannalaBrandt4, 960, 960}},
      {"monadofork_msdmi_calib.json", {2, CameraType::KannalaBrandt4, 960, 960}},
      {"monadofork_odysseyplus_kb4_calib.json", {2, CameraType::KannalaBrandt4, 640, 480}},
      {"monadofork_odysseyplus_rt8_calib.json", {2, CameraType::PinholeRadtan8, 640, 480}},
      {"monadofork_reverbg2v2_calib.json", {4, CameraType::PinholeRadtan8, 640, 480}},
  };
  return m;
}

TEST_F(CalibrationIoTest, LoadsEveryShippedBasaltCalibration) {
  std::size_t seen = 0;
  for (const auto& entry : fs::directory_iterator(vkvio::test::repo_data_dir() / "calib")) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() != ".json" || name.find("_config") != std::string::npos) continue;
    ++seen;
    SCOPED_TRACE(name);
    const auto it = shipped_calibs().find(name);
    ASSERT_NE(it, shipped_calibs().end()) << "a new calibration file: add it to the table";
    EXPECT_EQ(detect_calibration_format(entry.path()), CalibrationFormat::BasaltJson);
    const camera::Calibration calib = load_calibration(entry.path());
    ASSERT_EQ(calib.num_cameras(), it->second.num_cameras);
    ASSERT_EQ(calib.T_imu_cam.size(), it->second.num_cameras);
    for (std::size_t i = 0; i < calib.num_cameras(); ++i) {
      EXPECT_EQ(calib.cameras[i].type(), it->second.type);
      EXPECT_EQ(calib.resolution[i], Eigen::Vector2i(it->second.width, it->second.height));
    }
    // save → load is exact.
    const fs::path out = dir_ / name;
    save_calibration_json(calib, out);
    expect_same_calibration(calib, load_calibration(out), name);
  }
  EXPECT_EQ(seen, shipped_calibs().size());
}

TEST_F(CalibrationIoTest, EurocDoubleSphereKnownValues) {
  const auto calib = load_calibration(vkvio::test::repo_data_dir() / "calib" / "basalt_euroc_ds_calib.json");
  const auto& p = calib.cameras[0].params();
  // fx 349.756, fy 348.725, cx 365.894, cy 249.330, ξ −0.24096, α 0.56700
  EXPECT_EQ(p[0], 349.7560023050409);
  EXPECT_EQ(p[1], 348.72454229977035);
  EXPECT_EQ(p[2], 365.89440762590147);
  EXPECT_EQ(p[3], 249.32995565708703);
  EXPECT_EQ(p[4], -0.2409573942178872);
  EXPECT_EQ(p[5], 0.566996899163044);
  EXPECT_EQ(calib.T_imu_cam[0].translation(),
            (Eigen::Vector3d(-0.016774788924641532, -0.068938940687127, 0.005139123188382424)));
  const Eigen::Quaterniond q = calib.T_imu_cam[0].unit_quaternion();
  EXPECT_NEAR(q.x(), -0.007239825785317818, 1e-15);
  EXPECT_NEAR(q.w(), 0.7123125505904486, 1e-15);
  // accel bias (−0.00303, 0.12000, 0.06709), gyro bias (−0.00219, 0.02043, 0.07668), M = 0.
  EXPECT_EQ(calib.imu.calib_accel_bias.head<3>(),
            Eigen::Vector3d(-0.003025405479279035, 0.1200005286487319, 0.06708820471592454));
  EXPECT_EQ(calib.imu.calib_gyro_bias[2], 0.07668367023977922);
  EXPECT_EQ(calib.imu.calib_accel_bias.tail<6>(), (Eigen::Matrix<double, 6, 1>::Zero()));
  EXPECT_EQ(calib.imu.imu_update_rate_hz, 200.0);
  EXPECT_EQ(calib.imu.accel_noise_std, Eigen::Vector3d::Constant(0.016));
  EXPECT_EQ(calib.imu.gyro_noise_std, Eigen::Vector3d::Constant(0.000282));
  EXPECT_EQ(calib.imu.accel_bias_std, Eigen::Vector3d::Constant(0.001));
  EXPECT_EQ(calib.imu.gyro_bias_std, Eigen::Vector3d::Constant(0.0001));
  EXPECT_EQ(calib.cam_time_offset_ns, 0);
  // The stereo baseline of the EuRoC rig is 11 cm.
  EXPECT_NEAR((calib.T_imu_cam[1].translation() - calib.T_imu_cam[0].translation()).norm(), 0.110, 0.002);
}

TEST_F(CalibrationIoTest, Radtan8RpmaxIsReadOrEstimated) {
  const auto odyssey =
      load_calibration(vkvio::test::repo_data_dir() / "calib" / "monadofork_odysseyplus_rt8_calib.json");
  EXPECT_EQ(odyssey.cameras[0].rpmax(), 2.794111490249634);
  EXPECT_EQ(odyssey.cameras[0].params()[9], 0.8943193554878235);  // k4
  EXPECT_EQ(odyssey.imu.imu_update_rate_hz, 250.0);
  EXPECT_EQ(odyssey.imu.accel_noise_std, Eigen::Vector3d::Constant(0.010700000450015068));
  EXPECT_EQ(odyssey.imu.calib_gyro_bias[11], -0.0008063316345214844);
  // The EuRoC radtan file says rpmax = −1 ("estimate"); EuRoC's k1, k2 never fold back: no limit.
  const auto euroc = load_calibration(vkvio::test::repo_data_dir() / "calib" / "monadofork_euroc_rt8_calib.json");
  EXPECT_EQ(euroc.cameras[0].rpmax(), 0.0);
  EXPECT_EQ(euroc.cameras[0].params()[4], -0.28340811);
}

TEST_F(CalibrationIoTest, HiltiHasFiveCameras) {
  const auto calib = load_calibration(vkvio::test::repo_data_dir() / "calib" / "monadofork_hilti_ds_calib.json");
  ASSERT_EQ(calib.num_cameras(), 5u);
  EXPECT_EQ(calib.cameras[4].params()[0], 278.3976903449578);
  EXPECT_EQ(calib.imu.imu_update_rate_hz, 398.89442421384854);
}

// ../shared's kitti_raw_0001/basalt_calib.json (drive 0001's rectified pair in Basalt's layout, no
// IMU: every IMU field zero), written out here with the same values as the real file.
TEST_F(CalibrationIoTest, KittiBasaltCalibration) {
  const nlohmann::json pose0 = {{"px", 0.0}, {"py", 0.0}, {"pz", 0.0}, {"qx", 0.0},
                                {"qy", 0.0}, {"qz", 0.0}, {"qw", 1.0}};
  nlohmann::json pose1 = pose0;
  pose1["px"] = 0.5371505882506209;
  const nlohmann::json pinhole = {
      {"camera_type", "pinhole"},
      {"intrinsics", {{"fx", 721.5377}, {"fy", 721.5377}, {"cx", 609.5593}, {"cy", 172.854}}}};
  const nlohmann::json doc = {{"value0",
                               {{"T_imu_cam", {pose0, pose1}},
                                {"intrinsics", {pinhole, pinhole}},
                                {"resolution", {{1242, 375}, {1242, 375}}},
                                {"vignette", nlohmann::json::array()},
                                {"calib_accel_bias", std::vector<double>(9, 0.0)},
                                {"calib_gyro_bias", std::vector<double>(12, 0.0)},
                                {"imu_update_rate", 0.0},
                                {"accel_noise_std", {0.0, 0.0, 0.0}},
                                {"gyro_noise_std", {0.0, 0.0, 0.0}},
                                {"accel_bias_std", {0.0, 0.0, 0.0}},
                                {"gyro_bias_std", {0.0, 0.0, 0.0}},
                                {"cam_time_offset_ns", 0}}}};
  write_text(dir_ / "basalt_calib.json", doc.dump(4));
  const auto calib = load_calibration(dir_ / "basalt_calib.json");
  ASSERT_EQ(calib.num_cameras(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(calib.cameras[i].type(), CameraType::Pinhole);
    EXPECT_EQ(calib.cameras[i].params(), Eigen::Vector4d(721.5377, 721.5377, 609.5593, 172.854));
    EXPECT_EQ(calib.resolution[i], Eigen::Vector2i(1242, 375));
  }
  EXPECT_EQ(calib.T_imu_cam[1].translation(), Eigen::Vector3d(0.5371505882506209, 0, 0));
  EXPECT_EQ(calib.imu.imu_update_rate_hz, 0.0);  // no IMU: the file's zeros are kept
}

// --- save / load and Basalt JSON errors ----------------------------------------------------------

camera::Calibration synthetic_rig() {
  camera::Calibration c;
  const auto add = [&](CameraType type, std::initializer_list<double> values, double rpmax, int w, int h) {
    Eigen::VectorXd p(static_cast<Eigen::Index>(values.size()));
    Eigen::Index i = 0;
    for (const double v : values) p[i++] = v;
    c.cameras.emplace_back(type, p, rpmax);
    c.resolution.emplace_back(w, h);
    const double k = static_cast<double>(c.T_imu_cam.size());
    c.T_imu_cam.push_back(
        SE3d(SO3d::exp(Eigen::Vector3d(0.1 * k, -0.2, 1.0 / 3.0)), Eigen::Vector3d(k / 7.0, -0.01, 0.02)));
  };
  add(CameraType::Pinhole, {500.1, 500.2, 320.3, 240.4}, 0, 640, 480);
  add(CameraType::PinholeRadtan8,
      {269.06, 269.17, 324.33, 245.23, 0.6257, 0.4661, -1.85e-4, -4.29e-5, 0.00418, 0.8943, 0.5425, 0.0662},
      2.794111490249634, 640, 480);
  add(CameraType::KannalaBrandt4, {420.5, 420.7, 469.5, 479.1, 0.193, 0.042, -0.233, 0.095}, 0, 960, 960);
  add(CameraType::DoubleSphere, {349.756, 348.725, 365.894, 249.330, -0.241, 0.567}, 0, 752, 480);
  add(CameraType::Eucm, {460.8, 459.4, 365.9, 249.3, 0.59, 1.127}, 0, 752, 480);
  add(CameraType::Ucm, {300.0, 300.5, 256.0, 255.0, 0.65}, 0, 512, 512);
  for (int i = 0; i < 9; ++i) c.imu.calib_accel_bias[i] = 0.001 * (i + 1) / 3.0;
  for (int i = 0; i < 12; ++i) c.imu.calib_gyro_bias[i] = -0.0001 * (i + 1) / 7.0;
  c.imu.imu_update_rate_hz = 398.89442421384854;
  c.imu.accel_noise_std = Eigen::Vector3d(0.01, 0.02, 0.03);
  c.imu.gyro_noise_std = Eigen::Vector3d(1e-4, 2e-4, 3e-4);
  c.imu.accel_bias_std = Eigen::Vector3d(1e-3, 2e-3, 3e-3);
  c.imu.gyro_bias_std = Eigen::Vector3d(1e-5, 2e-5, 3e-5);
  c.cam_time_offset_ns = -1234567;
  return c;
}

TEST_F(CalibrationIoTest, SaveThenLoadRoundTripsEveryModel) {
  const auto rig = synthetic_rig();
  const fs::path file = dir_ / "rig.json";
  save_calibration_json(rig, file);
  expect_same_calibration(rig, load_calibration(file), "synthetic rig");
  // The file is Basalt's layout: value0 with the fields in Basalt's order.
  std::ifstream in(file);
  const auto doc = nlohmann::json::parse(in);
  ASSERT_TRUE(doc.contains("value0"));
  EXPECT_EQ(doc["value0"]["intrinsics"][1]["camera_type"], "pinhole-radtan8");
  EXPECT_EQ(doc["value0"]["intrinsics"][1]["intrinsics"]["rpmax"], 2.794111490249634);
  EXPECT_EQ(doc["value0"]["intrinsics"][3]["intrinsics"]["xi"], -0.241);
  EXPECT_EQ(doc["value0"]["resolution"][2], nlohmann::json::array({960, 960}));
  EXPECT_EQ(doc["value0"]["calib_gyro_bias"].size(), 12u);
  EXPECT_FALSE(fs::exists(dir_ / ".rig.json.tmp"));
}

/// A valid 2-camera Basalt JSON that each error case then breaks in one place.
nlohmann::json basalt_doc() {
  nlohmann::json pose = {{"px", 0.1}, {"py", 0.0}, {"pz", 0.0}, {"qx", 0.0}, {"qy", 0.0}, {"qz", 0.0}, {"qw", 1.0}};
  nlohmann::json ds = {
      {"camera_type", "ds"},
      {"intrinsics", {{"fx", 349.7}, {"fy", 348.7}, {"cx", 365.9}, {"cy", 249.3}, {"xi", -0.24}, {"alpha", 0.57}}}};
  return {{"value0",
           {{"T_imu_cam", {pose, pose}},
            {"intrinsics", {ds, ds}},
            {"resolution", {{752, 480}, {752, 480}}},
            {"calib_accel_bias", std::vector<double>(9, 0.0)},
            {"calib_gyro_bias", std::vector<double>(12, 0.0)}}}};
}

TEST_F(CalibrationIoTest, MinimalBasaltJsonGetsDefaults) {
  auto doc = basalt_doc();
  doc["value0"].erase("calib_accel_bias");
  doc["value0"].erase("calib_gyro_bias");
  write_text(dir_ / "calib.json", doc.dump());
  const auto calib = load_calibration(dir_ / "calib.json");
  EXPECT_EQ(calib.num_cameras(), 2u);
  EXPECT_EQ(calib.imu.imu_update_rate_hz, 200.0);
  EXPECT_EQ(calib.imu.gyro_noise_std, Eigen::Vector3d::Constant(0.000282));
  EXPECT_EQ(calib.imu.calib_accel_bias, (Eigen::Matrix<double, 9, 1>::Zero()));
}

class BasaltJsonErrorTest : public CalibrationIoTest {
 protected:
  /// Writes `doc` to calib.json and returns the load error with the file's path replaced by "calib.json".
  std::string load_error(const nlohmann::json& doc) { return load_error_text(doc.dump()); }
  std::string load_error_text(const std::string& text) {
    const fs::path file = dir_ / "calib.json";
    write_text(file, text);
    std::string message = error_of([&] { load_calibration(file); });
    const std::string prefix = file.string();
    if (message.rfind(prefix, 0) == 0) message.replace(0, prefix.size(), "calib.json");
    return message;
  }
};

TEST_F(BasaltJsonErrorTest, UnsupportedCameraType) {
  auto doc = basalt_doc();
  doc["value0"]["intrinsics"][1]["camera_type"] = "fisheye62";
  EXPECT_EQ(load_error(doc),
            "calib.json: value0.intrinsics[1].camera_type = \"fisheye62\" is not supported (expected one of: pinhole, "
            "pinhole-radtan8, kb4, ds, eucm, ucm)");
}

TEST_F(BasaltJsonErrorTest, AConfigIsRefusedNamingWhatItIs) {
  // On 9cb03b6 a config given as --calib failed on its first missing field, value0.T_imu_cam.
  EXPECT_EQ(load_error(nlohmann::json{{"value0", {{"config.optical_flow_levels", 3}}}}),
            "calib.json: this is a config (value0.\"config.optical_flow_levels\", ...), not a calibration "
            "(value0.T_imu_cam, value0.intrinsics): give it as --config");
}

TEST_F(BasaltJsonErrorTest, MissingFields) {
  auto doc = basalt_doc();
  doc["value0"]["intrinsics"][0]["intrinsics"].erase("alpha");
  EXPECT_EQ(load_error(doc), "calib.json: missing field value0.intrinsics[0].intrinsics.alpha");
  doc = basalt_doc();
  doc["value0"].erase("resolution");
  EXPECT_EQ(load_error(doc), "calib.json: missing field value0.resolution");
  doc = basalt_doc();
  doc["value0"]["T_imu_cam"][1].erase("qw");
  EXPECT_EQ(load_error(doc), "calib.json: missing field value0.T_imu_cam[1].qw");
  EXPECT_EQ(load_error(nlohmann::json{{"intrinsics", 1}}),
            "calib.json: missing field value0 (expected Basalt's calibration layout {\"value0\": {...}})");
}

TEST_F(BasaltJsonErrorTest, CountsMustAgree) {
  auto doc = basalt_doc();
  doc["value0"]["T_imu_cam"].erase(1);
  EXPECT_EQ(load_error(doc),
            "calib.json: value0.T_imu_cam has 1 entries but value0.intrinsics has 2 (expected one per camera)");
  doc = basalt_doc();
  doc["value0"]["resolution"].push_back({752, 480});
  EXPECT_EQ(load_error(doc),
            "calib.json: value0.resolution has 3 entries but value0.intrinsics has 2 (expected one per camera)");
  doc = basalt_doc();
  doc["value0"]["resolution"][0] = {752};
  EXPECT_EQ(load_error(doc), "calib.json: value0.resolution[0] has 1 entries (expected 2)");
  doc = basalt_doc();
  doc["value0"]["calib_accel_bias"] = std::vector<double>(6, 0.0);
  EXPECT_EQ(load_error(doc), "calib.json: value0.calib_accel_bias has 6 entries (expected 9)");
  doc = basalt_doc();
  doc["value0"]["intrinsics"] = nlohmann::json::array();
  EXPECT_EQ(load_error(doc), "calib.json: value0.intrinsics is empty (expected one entry per camera)");
}

TEST_F(BasaltJsonErrorTest, BadQuaternions) {
  auto doc = basalt_doc();
  doc["value0"]["T_imu_cam"][0]["qw"] = 0.9;
  EXPECT_EQ(load_error(doc),
            "calib.json: value0.T_imu_cam[0] quaternion (qx qy qz qw) = (0 0 0 0.9) is not unit length (norm 0.9)");
  doc = basalt_doc();
  doc["value0"]["T_imu_cam"][1]["qx"] = nullptr;  // how a NaN is written by JSON libraries
  EXPECT_EQ(load_error(doc), "calib.json: value0.T_imu_cam[1].qx is null (expected a number)");
  // Python's json.dump writes NaN, which is not JSON.
  std::string text = basalt_doc().dump();
  text.replace(text.find("\"qw\":1.0"), 8, "\"qw\":NaN");
  const std::string message = load_error_text(text);
  EXPECT_EQ(message.rfind("calib.json: not valid JSON (byte ", 0), 0u) << message;
}

TEST_F(BasaltJsonErrorTest, WrongTypesAndValues) {
  auto doc = basalt_doc();
  doc["value0"]["intrinsics"][0]["intrinsics"]["fx"] = "349.7";
  EXPECT_EQ(load_error(doc),
            "calib.json: value0.intrinsics[0].intrinsics.fx is the string \"349.7\" (expected a number)");
  doc = basalt_doc();
  doc["value0"]["intrinsics"][0]["intrinsics"]["fx"] = -1.0;
  EXPECT_EQ(load_error(doc), "calib.json: value0.intrinsics[0].intrinsics has fx = -1, fy = 348.7 (expected both > 0)");
  doc = basalt_doc();
  doc["value0"]["resolution"][1] = {0, 480};
  EXPECT_EQ(load_error(doc), "calib.json: value0.resolution[1] = [0, 480] is not a valid image size");
  doc = basalt_doc();
  doc["value0"]["resolution"][1] = {752.5, 480};
  EXPECT_EQ(load_error(doc), "calib.json: value0.resolution[1][0] is a number (expected an integer)");
}

TEST_F(CalibrationIoTest, MissingFileAndUnknownFormat) {
  const fs::path missing = dir_ / "nope.json";
  EXPECT_EQ(error_of([&] { load_calibration(missing); }), missing.string() + ": no such calibration file or folder");
  EXPECT_EQ(error_of([&] { load_basalt_calibration_json(missing); }),
            missing.string() + ": cannot open calibration file (no such file)");
  write_text(dir_ / "calib.xml", "<calib/>");
  EXPECT_EQ(error_of([&] { load_calibration(dir_ / "calib.xml"); }),
            (dir_ / "calib.xml").string() +
                ": unknown calibration format (expected Basalt .json, Kalibr .yaml, KITTI .txt or an EuRoC folder)");
  fs::create_directories(dir_ / "empty");
  EXPECT_NE(error_of([&] { load_calibration(dir_ / "empty"); }).find(": no calibration found in this folder"),
            std::string::npos);
  // A JSON without the .json extension is still recognised by its first character.
  write_text(dir_ / "calib.cfg", basalt_doc().dump());
  EXPECT_EQ(detect_calibration_format(dir_ / "calib.cfg"), CalibrationFormat::BasaltJson);
  EXPECT_EQ(load_calibration(dir_ / "calib.cfg").num_cameras(), 2u);
}

TEST_F(CalibrationIoTest, KittiTextIsDelegated) {
  const fs::path kitti = dir_ / "kitti_drive";
  write_text(kitti / "calib_cam_to_cam.txt", test_fixtures::kKitti0926CamToCam);
  EXPECT_EQ(detect_calibration_format(kitti / "calib_cam_to_cam.txt"), CalibrationFormat::Kitti);
  const auto calib = load_calibration(kitti / "calib_cam_to_cam.txt");
  ASSERT_EQ(calib.num_cameras(), 2u);
  EXPECT_EQ(calib.cameras[0].params()[0], 721.5377);
}

}  // namespace
}  // namespace vkvio::io
